<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Template for multi-host runs (docs/architecture.md §5, "Launcher and faults"): UDPv4 only, no
  shared memory (SHM ignores network namespaces and would prove nothing),
  whitelisted to the addresses of the run's own hosts, discovery by unicast
  initial peers (no multicast). Copy it, replace the 10.231.0.x addresses
  with the hosts of the scenario, and point VISFORM_DDS_PROFILE at the copy.
  The addresses below are the private /24 used by the network-namespace
  tests; they exist only inside those namespaces.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>visform_udp_hosts</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>10.231.0.1</address>
          <address>10.231.0.2</address>
        </interfaceWhiteList>
        <maxMessageSize>65500</maxMessageSize>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="visform_udp_only" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>visform_udp_hosts</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>3</sec></leaseAnnouncement>
          </discovery_config>
          <!-- no multicast: every host is listed as an initial peer -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>0.0.0.0</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>10.231.0.1</address></udpv4></locator>
            <locator><udpv4><address>10.231.0.2</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
