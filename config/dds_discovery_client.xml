<?xml version="1.0" encoding="UTF-8" ?>
<!-- Discovery-server client: as dds_multihost.xml (UDPv4 only, no shared
     memory), but a participant discovers the others through the Fast DDS
     discovery server instead of multicast, for networks without multicast
     (Wi-Fi, many clouds) and for large teams (docs/deploy.md). Start the server
     first, on the machine whose address is below:
         fastdds discovery -i 0 -l 0.0.0.0 -p 11811
     and replace 127.0.0.1 with that machine's address on every other machine.
     The prefix is the one `fastdds discovery -i 0` takes (server id 0).
     continuum-launch with its discovery-server option does not use this file: it starts its
     own server on a free port and points every process at it through
     ROS_DISCOVERY_SERVER. -->
<dds>
  <profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>continuum_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="continuum_discovery_client" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>continuum_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
