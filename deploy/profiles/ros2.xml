<?xml version="1.0" encoding="UTF-8" ?>
<!--
  For a stock ROS 2 node (rmw_fastrtps) that watches robot 2 of a running
  visform swarm on this machine (README, "Watching with ROS 2"):

    export ROS_DOMAIN_ID=42
    export FASTRTPS_DEFAULT_PROFILES_FILE=$PWD/deploy/profiles/ros2.xml   # Fast DDS 2.x (Humble, Jazzy)
    export FASTDDS_DEFAULT_PROFILES_FILE=$FASTRTPS_DEFAULT_PROFILES_FILE  # Fast DDS 3.x (Kilted)
    export RMW_FASTRTPS_USE_QOS_FROM_XML=1
    ros2 topic echo /robot2/cmd_vel geometry_msgs/msg/TwistStamped --qos-reliability best_effort

  Two things differ from a ROS 2 default:
  - Partition: every robot topic lives in DDS partition "robot<k>" (the
    isolation rule, libs/dds/README.md). The default publisher and subscriber
    profiles below put every endpoint of the node in partition robot2; for
    another robot, change the name.
  - Transport: UDPv4 on 127.0.0.1 only, no shared memory: Fast DDS 2.x (visform)
    and 3.x (newer ROS 2) do not share memory segments, and UDP on loopback
    keeps every packet on this machine, as visform's own profile does.
  tests/unit/dds/test_ros2_profile.cpp loads this file into a participant built
  as rmw_fastrtps builds one (default QoS, type names only) and checks that it
  matches and receives robot 2's odometry, and nothing of robot 3.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>visform_ros2_udp_localhost</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- a whole 640x480 rgb8 frame is 921 KB: big receive buffers -->
        <receiveBufferSize>4194304</receiveBufferSize>
        <sendBufferSize>4194304</sendBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="visform_ros2_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>visform_ros2_udp_localhost</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <publisher profile_name="visform_ros2_publisher" is_default_profile="true">
      <qos>
        <partition>
          <names>
            <name>robot2</name>
          </names>
        </partition>
      </qos>
    </publisher>

    <subscriber profile_name="visform_ros2_subscriber" is_default_profile="true">
      <qos>
        <partition>
          <names>
            <name>robot2</name>
          </names>
        </partition>
      </qos>
    </subscriber>
  </profiles>
</dds>
