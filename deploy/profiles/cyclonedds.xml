<?xml version="1.0" encoding="UTF-8"?>
<!-- The Cyclone DDS 0.10 domain that swarmform configures in code (transport/src/cyclone_bus.cpp),
     as a file: for vendor tools on the same network (CYCLONEDDS_URI=file://.../cyclonedds.xml
     ddsperf, cyclonedds ps). swarmform's own processes create their domain from this text in
     code and never read CYCLONEDDS_URI. Replace 127.0.0.1 with the host's address and list every
     host as a peer. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- On 127.x only (loopback's 64 KiB MTU); leave out on a real network. -->
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>62000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
      <LeaseDuration>6s</LeaseDuration>
      <SPDPInterval>1s</SPDPInterval>
    </Discovery>
    <Tracing><Verbosity>none</Verbosity></Tracing>
  </Domain>
</CycloneDDS>
