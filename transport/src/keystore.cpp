// Key sets for DDS-Security with OpenSSL's libcrypto (the library both vendors' plugins use),
// not the openssl command: one program, errors that name the file, and validity dates set
// exactly. The recipe (ECDSA P-256, clear-signed S/MIME with a text/plain part, subjects of
// one CN) is the one both Debian builds accept: docs/security-research.md.
#include "swarmform/transport/keystore.hpp"

#include <fcntl.h>
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <fnmatch.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/sha.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "swarmform/error.hpp"
#include "topics.hpp"

namespace swarmform::transport {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::system_clock;

template <auto Free>
struct Deleter {
  template <class T>
  void operator()(T* p) const {
    Free(p);
  }
};
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509_free>>;
using Bio = std::unique_ptr<BIO, Deleter<BIO_free_all>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX_free>>;

std::string openssl_error() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "OpenSSL gave no reason";
  char text[256];
  ERR_error_string_n(e, text, sizeof text);
  return text;
}

// ------------------------------------------------------------------ files

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  if (!in || s.str().empty())
    throw InputError(path, "", "cannot read the file (a key set is made by `swarmform keys`)");
  return s.str();
}
// A secret (a private key) is made 0600 before a byte of it is written.
void write_text(const fs::path& path, const std::string& text, bool secret = false) {
  const int fd =
      ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, secret ? 0600 : 0644);
  bool ok = fd >= 0 && (!secret || ::fchmod(fd, 0600) == 0);
  for (std::size_t done = 0; ok && done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    ok = n > 0;
    done += ok ? static_cast<std::size_t>(n) : 0;
  }
  if (fd >= 0) ok = ::close(fd) == 0 && ok;
  if (!ok) throw InputError(path.string(), "", "cannot write the file");
}
Bio memory_bio(const std::string& text) {
  return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}
std::string bio_text(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return std::string(data, static_cast<std::size_t>(n));
}

Cert read_cert(const std::string& path) {
  const std::string text = read_text(path);
  Cert c(PEM_read_bio_X509(memory_bio(text).get(), nullptr, nullptr, nullptr));
  if (!c) throw InputError(path, "", "is not a PEM certificate: " + openssl_error());
  return c;
}
Key read_key(const std::string& path) {
  const std::string text = read_text(path);
  // No passphrase prompt: an encrypted key is refused, never asked for on a terminal.
  pem_password_cb* no_passphrase = [](char*, int, int, void*) { return -1; };
  Key k(PEM_read_bio_PrivateKey(memory_bio(text).get(), nullptr, no_passphrase, nullptr));
  if (!k) throw InputError(path, "", "is not an unencrypted PEM private key: " + openssl_error());
  return k;
}
std::string pem(const X509* c) {
  Bio b(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509(b.get(), const_cast<X509*>(c));
  return bio_text(b.get());
}
std::string pem(const EVP_PKEY* k) {  // PKCS#8, unencrypted: the form both vendors read
  Bio b(BIO_new(BIO_s_mem()));
  PEM_write_bio_PrivateKey(b.get(), const_cast<EVP_PKEY*>(k), nullptr, nullptr, 0, nullptr,
                           nullptr);
  return bio_text(b.get());
}

// ------------------------------------------------------------------ certificates

std::string subject_text(const X509* c) {  // RFC 2253, as both vendors compare it
  Bio b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), X509_get_subject_name(c), 0, XN_FLAG_RFC2253);
  return bio_text(b.get());
}

std::vector<unsigned char> prefix_of_name(const X509_NAME* name) {
  unsigned char* der = nullptr;
  const int n = i2d_X509_NAME(name, &der);
  if (n <= 0) throw std::runtime_error("OpenSSL: cannot encode a subject: " + openssl_error());
  unsigned char md[SHA256_DIGEST_LENGTH];
  SHA256(der, static_cast<std::size_t>(n), md);
  OPENSSL_free(der);
  // DDS-Security 9.3.3: bit 0 is 1, bits 1..47 are the digest's first 47 bits.
  std::vector<unsigned char> out(6);
  unsigned char high = 0x80;
  for (int i = 0; i < 6; ++i) {
    out[static_cast<std::size_t>(i)] = static_cast<unsigned char>(high | (md[i] >> 1));
    high = static_cast<unsigned char>(md[i] << 7);
  }
  return out;
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* e = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (!e) throw std::runtime_error("OpenSSL: cannot make an extension: " + openssl_error());
  X509_add_ext(cert, e, -1);
  X509_EXTENSION_free(e);
}

Key new_key() {
  Key k(EVP_EC_gen("P-256"));
  if (!k) throw std::runtime_error("OpenSSL: cannot make a P-256 key: " + openssl_error());
  return k;
}

// A certificate for `cn` with `key`, signed by `issuer` (null: self-signed, a CA).
Cert new_cert(const std::string& cn, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key,
              const KeystoreOptions& o) {
  Cert c(X509_new());
  X509_set_version(c.get(), 2);
  unsigned char serial[16];
  if (RAND_bytes(serial, sizeof serial) != 1)
    throw std::runtime_error("OpenSSL: no random serial: " + openssl_error());
  serial[0] &= 0x7f;  // positive
  BIGNUM* bn = BN_bin2bn(serial, sizeof serial, nullptr);
  BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(c.get()));
  BN_free(bn);
  ASN1_TIME_set(X509_getm_notBefore(c.get()), Clock::to_time_t(o.not_before));
  ASN1_TIME_set(X509_getm_notAfter(c.get()), Clock::to_time_t(o.not_after));
  X509_NAME* name = X509_get_subject_name(c.get());
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1, 0);
  X509_set_issuer_name(c.get(), issuer ? X509_get_subject_name(issuer) : name);
  X509_set_pubkey(c.get(), key);
  X509* signer = issuer ? issuer : c.get();
  if (!issuer) {  // digitalSignature: the CA also signs the governance and permissions (S/MIME)
    add_extension(c.get(), signer, NID_basic_constraints, "critical,CA:TRUE");
    add_extension(c.get(), signer, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    add_extension(c.get(), signer, NID_basic_constraints, "critical,CA:FALSE");
    add_extension(c.get(), signer, NID_key_usage, "critical,digitalSignature");
  }
  add_extension(c.get(), signer, NID_subject_key_identifier, "hash");
  add_extension(c.get(), signer, NID_authority_key_identifier, "keyid:always");
  if (X509_sign(c.get(), issuer_key ? issuer_key : key, EVP_sha256()) == 0)
    throw std::runtime_error("OpenSSL: cannot sign a certificate: " + openssl_error());
  return c;
}

// Clear-signed S/MIME with a text/plain part: `openssl smime -sign -text`, what both vendors'
// PKCS7_verify(..., PKCS7_TEXT) accepts.
std::string smime_sign(const std::string& text, X509* ca, EVP_PKEY* ca_key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Bio in = memory_bio(text);
  Pkcs7 p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), flags));
  if (!p7) throw std::runtime_error("OpenSSL: cannot sign: " + openssl_error());
  Bio out(BIO_new(BIO_s_mem()));
  Bio again = memory_bio(text);
  if (SMIME_write_PKCS7(out.get(), p7.get(), again.get(), flags) != 1)
    throw std::runtime_error("OpenSSL: cannot write S/MIME: " + openssl_error());
  return bio_text(out.get());
}

// The text a CA-signed S/MIME file carries, or an InputError naming the file.
std::string smime_verified_text(const std::string& path, X509* ca) {
  const std::string signed_text = read_text(path);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(memory_bio(signed_text).get(), &content));
  Bio content_owner(content);
  if (!p7) throw InputError(path, "", "is not an S/MIME signed document: " + openssl_error());
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1)
    throw InputError(path, "", "is not signed by the key set's CA: " + openssl_error());
  return bio_text(out.get());
}

std::string utc(Clock::time_point t, const char* format) {
  return fmt::format(fmt::runtime(format), fmt::gmtime(Clock::to_time_t(t)));
}

// ------------------------------------------------------------------ documents

struct Grants {
  std::vector<std::string> publish, subscribe;
};

// What each role may do, by topic name (idl/README.md; transport/src/topics.hpp's reads/writes).
Grants grants_of(const IdentitySpec& id) {
  const std::string states = std::string(kStatesTopic) + "_*", cells = "swarmform_cell_*";
  switch (id.role) {
    case agents::Role::kCoordinator:
      return {{kConfigTopic, kGroupingTopic, kControlTopic, kVerdictTopic, kPulseTopic},
              {kHelloTopic, kPlanTopic, kHeartbeatTopic, states}};
    case agents::Role::kGroupAgent: {
      Grants g{{kPlanTopic, kHeartbeatTopic},
               {kConfigTopic, kGroupingTopic, kControlTopic, kPulseTopic}};
      for (int group : id.groups) {
        g.publish.push_back(command_topic_name(group));
        g.subscribe.push_back(group_states_topic_name(group));
      }
      // Its commands to each robot agent: the topics named by its id, its first group.
      if (!id.groups.empty())
        g.publish.push_back(
            command_topic_name(*std::min_element(id.groups.begin(), id.groups.end())) + "_*");
      return g;
    }
    case agents::Role::kRobotAgent:
      return {{kHelloTopic, kHeartbeatTopic, states, cells},
              {kConfigTopic, kGroupingTopic, kControlTopic, kVerdictTopic, kPulseTopic,
               std::string(kCommandTopic) + "_*", cells}};
    case agents::Role::kWatcher:  // reads, never writes (docs/watch.md)
      return {{},
              {kConfigTopic, kHelloTopic, kGroupingTopic, kControlTopic, kVerdictTopic,
               kHeartbeatTopic, kPulseTopic, states}};
  }
  return {};
}

// Every topic of every domain rule: authenticated, access-controlled, encrypted. Each RTPS
// message is encrypted and authenticated with its sender's key (rtps_protection); the
// submessages' metadata is not encrypted a second time (metadata_protection NONE): inside an
// encrypted message it adds nothing against an outsider; against an insider (a participant of
// the run) it would hide submessage headers and guard a writer's heartbeats and gaps from
// participants that do not read it, where an insider with a robot agent's permissions can
// already write states. It cost a sixth of the secured rate (docs/dds-notes.md 9b).
// Each payload is encrypted again with its writer's key, which only the readers access
// control admits get (data_protection), on every topic a robot agent may not read: a
// participant of the run that sniffs cannot read the group agents' and the coordinator's
// inputs. The topics every robot agent may read (config, grouping, control, verdict, pulse,
// commands, cells) are not: a stolen robot-agent key reads them as a reader anyway, and the
// second pass cost Fast DDS an eighth of its secured rate (docs/dds-notes.md 9b).
std::string governance_xml(int domain) {
  std::string rules;
  auto rule = [&](const std::string& expression, const char* data) {
    rules += fmt::format(R"(        <topic_rule>
          <topic_expression>{}</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>NONE</metadata_protection_kind>
          <data_protection_kind>{}</data_protection_kind>
        </topic_rule>
)",
                         expression, data);
  };
  // The first rule whose expression matches a topic is its rule.
  for (const auto& topic : grants_of({"", agents::Role::kRobotAgent, {}}).subscribe)
    rule(topic, "NONE");
  rule("*", "ENCRYPT");
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id>{}</id></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
{}      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)",
                     domain, rules);
}

std::string topics_xml(const std::vector<std::string>& topics) {
  std::string s = "<topics>";
  for (const auto& t : topics) s += "<topic>" + t + "</topic>";
  return s + "</topics>";
}

std::string permissions_xml(const IdentitySpec& id, const std::vector<std::string>& subjects,
                            const KeystoreOptions& o) {
  const Grants g = grants_of(id);
  std::string grants;
  for (std::size_t i = 0; i < subjects.size(); ++i)
    grants += fmt::format(
        R"(
    <grant name="{}_{}">
      <subject_name>{}</subject_name>
      <validity><not_before>{}</not_before><not_after>{}</not_after></validity>
      <allow_rule>
        <domains><id>{}</id></domains>{}
        <subscribe>{}</subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>)",
        id.name, i, subjects[i], utc(o.not_before, "{:%Y-%m-%dT%H:%M:%S}"),
        utc(o.not_after, "{:%Y-%m-%dT%H:%M:%S}"), o.domain,
        // A watcher publishes nothing: no element (Fast DDS 2.9 refuses an
        // empty <topics>).
        g.publish.empty() ? "" : "\n        <publish>" + topics_xml(g.publish) + "</publish>",
        topics_xml(g.subscribe));
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>{}
  </permissions>
</dds>
)",
                     grants);
}

// A CN for `name` under `vendor` whose PKI-DH GUID prefix is below 0xc0 for Cyclone DDS and
// at or above it for Fast DDS. The smaller GUID begins a handshake, and Fast DDS 2.9 begins
// it with a key agreement Cyclone 0.10 cannot read (docs/security-research.md 5.1), so in
// every mixed pair Cyclone must begin.
std::string vendor_cn(const std::string& name, Vendor vendor) {
  for (int n = 0;; ++n) {
    const std::string cn = fmt::format("{}.{}.{}", name, to_string(vendor), n);
    std::unique_ptr<X509_NAME, Deleter<X509_NAME_free>> x(X509_NAME_new());
    X509_NAME_add_entry_by_txt(x.get(), "CN", MBSTRING_ASC,
                               reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1, 0);
    const bool low = prefix_of_name(x.get())[0] < 0xc0;
    if (low == (vendor == Vendor::kCycloneDds)) return cn;
  }
}

// The inner text of every <tag> or <tag attributes...> element of `xml`, in order.
std::vector<std::string> elements(const std::string& xml, const std::string& tag) {
  std::vector<std::string> out;
  for (std::size_t at = 0;;) {
    const std::size_t open = xml.find("<" + tag, at);
    if (open == std::string::npos) break;
    const std::size_t after = open + tag.size() + 1;
    if (after >= xml.size() || (xml[after] != '>' && xml[after] != ' ')) {  // <id_range> vs <id>
      at = after;
      continue;
    }
    const std::size_t begin = xml.find('>', open);
    const std::size_t close = xml.find("</" + tag + ">", begin);
    if (begin == std::string::npos || close == std::string::npos) break;
    out.push_back(xml.substr(begin + 1, close - begin - 1));
    at = close + tag.size() + 3;
  }
  return out;
}
std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}
long number(const std::string& text, long fallback) {
  try {
    return std::stol(text);
  } catch (const std::exception&) {
    return fallback;
  }
}

// Whether any <domains> element of a governance text or an allow rule holds `domain`, as an
// <id> or within an <id_range> (whose <min> or <max> may be missing).
bool grants_domain(const std::string& xml, int domain) {
  for (const auto& block : elements(xml, "domains")) {
    for (const auto& id : elements(block, "id"))
      if (number(trimmed(id), -1) == domain) return true;
    for (const auto& range : elements(block, "id_range")) {
      const auto lo = elements(range, "min"), hi = elements(range, "max");
      if (number(lo.empty() ? "0" : trimmed(lo[0]), 0) <= domain &&
          domain <= number(hi.empty() ? "2147483647" : trimmed(hi[0]), 2147483647))
        return true;
    }
  }
  return false;
}

}  // namespace

std::string identity_name(agents::Role role, int id) {
  switch (role) {
    case agents::Role::kCoordinator:
      return "coordinator";
    case agents::Role::kGroupAgent:
      return fmt::format("group_agent_{}", id);
    case agents::Role::kRobotAgent:
      return fmt::format("robot_agent_{}", id);
    case agents::Role::kWatcher:
      return "watcher";
  }
  return "";
}

void make_keystore(const std::string& dir_name, const std::vector<IdentitySpec>& identities,
                   const KeystoreOptions& o) {
  const fs::path dir(dir_name);
  std::error_code ec;
  fs::create_directories(dir / "private", ec);
  if (ec) throw InputError(dir_name, "", "cannot make the folder: " + ec.message());
  ::chmod((dir / "private").c_str(), 0700);
  const fs::path ca_cert = dir / "ca.cert.pem", ca_key = dir / "private" / "ca.key.pem";
  Key key;
  Cert ca;
  if (!o.new_ca && fs::exists(ca_cert) != fs::exists(ca_key))
    throw InputError(fs::exists(ca_cert) ? ca_key.string() : ca_cert.string(), "",
                     "the key set's CA is half there: keys are made where the CA key is "
                     "(--new-ca replaces the CA, and with it every identity)");
  if (!o.new_ca && fs::exists(ca_cert)) {
    ca = read_cert(ca_cert.string());
    key = read_key(ca_key.string());
    if (X509_check_private_key(ca.get(), key.get()) != 1) {
      ERR_clear_error();
      throw InputError(ca_key.string(), "", "is not the key of " + ca_cert.string());
    }
  } else {
    key = new_key();
    KeystoreOptions ca_validity = o;  // the CA outlives the identities it signs
    ca_validity.not_after = std::max(o.not_after, Clock::now() + std::chrono::hours(24 * 3650));
    ca = new_cert("swarmform-ca", key.get(), nullptr, nullptr, ca_validity);
    write_text(ca_key, pem(key.get()), true);
    write_text(ca_cert, pem(ca.get()));
  }
  const std::string governance = governance_xml(o.domain);
  write_text(dir / "governance.xml", governance);
  write_text(dir / "governance.p7s", smime_sign(governance, ca.get(), key.get()));
  for (const auto& id : identities) {
    const fs::path home = dir / id.name;
    fs::create_directories(home, ec);
    if (ec) throw InputError(home.string(), "", "cannot make the folder: " + ec.message());
    Key own = new_key();
    write_text(home / "key.pem", pem(own.get()), true);
    std::vector<std::string> subjects;
    for (Vendor v : {Vendor::kCycloneDds, Vendor::kFastDds}) {
      Cert c = new_cert(vendor_cn(id.name, v), own.get(), ca.get(), key.get(), o);
      write_text(home / fmt::format("{}.cert.pem", to_string(v)), pem(c.get()));
      subjects.push_back(subject_text(c.get()));
    }
    const std::string permissions = permissions_xml(id, subjects, o);
    write_text(home / "permissions.xml", permissions);
    write_text(home / "permissions.p7s", smime_sign(permissions, ca.get(), key.get()));
  }
}

IdentityFiles identity_files(const std::string& dir, const std::string& name, Vendor vendor) {
  const fs::path d = fs::absolute(dir);
  return {(d / "ca.cert.pem").string(), (d / "governance.p7s").string(),
          (d / name / fmt::format("{}.cert.pem", to_string(vendor))).string(),
          (d / name / "key.pem").string(), (d / name / "permissions.p7s").string()};
}

void check_identity(const IdentityFiles& f, int domain, const std::vector<std::string>& publishes) {
  Cert ca = read_cert(f.ca);
  Cert cert = read_cert(f.cert);
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    const int err = X509_STORE_CTX_get_error(ctx.get());
    std::string why = X509_verify_cert_error_string(err);
    Bio b(BIO_new(BIO_s_mem()));
    ASN1_TIME_print(b.get(), X509_get0_notAfter(cert.get()));
    if (err == X509_V_ERR_CERT_HAS_EXPIRED) why += " (not after " + bio_text(b.get()) + ")";
    throw InputError(f.cert, "", "the certificate is not valid against " + f.ca + ": " + why);
  }
  Key key = read_key(f.key);
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    throw InputError(f.key, "", "is not the key of " + f.cert);
  }
  const std::string governance = smime_verified_text(f.governance, ca.get());
  if (!grants_domain(governance, domain))
    throw InputError(f.governance, "domains", fmt::format("has no rule for domain {}", domain));
  // The grant of this certificate's subject, and only its allow rules.
  const std::string permissions = smime_verified_text(f.permissions, ca.get());
  const std::string subject = subject_text(cert.get());
  std::vector<std::string> rules;
  bool named = false;
  for (const auto& grant : elements(permissions, "grant")) {
    const auto names = elements(grant, "subject_name");
    if (names.empty() || trimmed(names[0]) != subject) continue;
    named = true;
    rules = elements(grant, "allow_rule");
    break;
  }
  if (!named)
    throw InputError(f.permissions, "subject_name",
                     fmt::format("grants nothing to {} ({})", subject, f.cert));
  std::vector<std::string> on_domain;
  for (const auto& rule : rules)
    if (grants_domain(rule, domain)) on_domain.push_back(rule);
  if (on_domain.empty())
    throw InputError(f.permissions, "domains",
                     fmt::format("grants nothing on domain {} (a key set is for one domain: "
                                 "`swarmform keys --domain {}`)",
                                 domain, domain));
  for (const auto& topic : publishes) {
    bool granted = false;
    for (const auto& rule : on_domain)
      for (const auto& publish : elements(rule, "publish"))
        for (const auto& pattern : elements(publish, "topic"))
          granted = granted || ::fnmatch(trimmed(pattern).c_str(), topic.c_str(), 0) == 0;
    if (!granted)
      throw InputError(f.permissions, "publish",
                       fmt::format("does not let {} publish {} (its key set was made for "
                                   "another layout: `swarmform keys` again)",
                                   subject, topic));
  }
}

std::vector<std::string> topics_published_by(const IdentitySpec& id) {
  return grants_of(id).publish;
}

std::vector<unsigned char> guid_prefix_of(const std::string& cert_file) {
  Cert c = read_cert(cert_file);
  return prefix_of_name(X509_get_subject_name(c.get()));
}

}  // namespace swarmform::transport
