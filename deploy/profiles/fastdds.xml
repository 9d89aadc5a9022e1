<?xml version="1.0" encoding="UTF-8"?>
<!-- The Fast DDS 2.9 participant that swarmform configures in code (transport/src/fast_bus.cpp),
     as a profile: for vendor tools on the same network (e.g. FASTRTPS_DEFAULT_PROFILES_FILE for
     a Fast DDS monitor). swarmform's own processes never read XML: they ignore this file and
     every Fast DDS profile variable. Replace 127.0.0.1 with the host's address and list every
     host as an initial peer. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarmform_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <maxInitialPeersRange>100</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="swarmform" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>swarmform_udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>6</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
