<?xml version="1.0" encoding="UTF-8" ?>
<!--
  visform's default DDS configuration (docs/architecture.md §6): shared memory plus UDPv4
  restricted to 127.0.0.1, builtin transports off, so no DDS packet leaves
  this machine. libs/dds applies exactly this in code (dds::TransportOptions
  defaults), so processes need no environment variable; this file is the
  same configuration for tools that read XML (e.g. `fastdds` CLI, ROS 2 with
  FASTRTPS_DEFAULT_PROFILES_FILE) and for VISFORM_DDS_PROFILE.
  tests/unit/dds checks that file and code agree.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>visform_shm</transport_id>
        <type>SHM</type>
        <!-- 8 MB: several 921 KB rgb8 frames in flight (PLATFORM-NOTES) -->
        <segment_size>8388608</segment_size>
        <maxMessageSize>8388608</maxMessageSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>visform_udp_localhost</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxMessageSize>65500</maxMessageSize>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="visform_localhost" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>visform_shm</transport_id>
          <transport_id>visform_udp_localhost</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- a kill -9'd participant is dropped after 10 s, not 20 s (domain.hpp says why not less) -->
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>3</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
