<?xml version="1.0" encoding="UTF-8"?>
<!-- fastdds_loopback.xml — Fast DDS 2.9 on loopback only, matching shoal's embedded Cyclone
     configuration: built-in transports (UDP on every interface, shared memory) off, one UDPv4
     transport allowed on 127.0.0.1 alone, unicast discovery to 127.0.0.1 for participant indices
     0..32 (ports 7400 + 250·domain + 10 + 2·index), no multicast locators.
     tests/ros2/test_fastdds.cpp loads it; a ROS 2 node with rmw_fastrtps on the same machine can
     use it as FASTRTPS_DEFAULT_PROFILES_FILE (README.md, "Use with ROS 2 and Foxglove"). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>shoal_loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>33</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="shoal_loopback" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>shoal_loopback_udp</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
