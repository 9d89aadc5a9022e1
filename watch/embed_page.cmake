# Writes OUT, a C++ file defining swarmform::watch::live_page() as the text of IN.
file(READ ${IN} PAGE)
string(FIND "${PAGE}" ")PAGE\"" CLASH)
if(NOT CLASH EQUAL -1)
  message(FATAL_ERROR "${IN} holds the raw-string delimiter )PAGE\"")
endif()
file(WRITE ${OUT} "// Generated from watch/page/live.html by watch/embed_page.cmake.\n"
  "#include \"swarmform/watch/server.hpp\"\n"
  "namespace swarmform::watch {\n"
  "const std::string& live_page() {\n"
  "  static const std::string page = R\"PAGE(${PAGE})PAGE\";\n"
  "  return page;\n"
  "}\n"
  "}  // namespace swarmform::watch\n")
