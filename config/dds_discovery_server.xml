<?xml version="1.0" encoding="UTF-8" ?>
<!-- The discovery server's own profile: continuum-launch with its discovery-server option
     starts fast-discovery-server with -x and this file (the address and port
     stay its -l and -p). SERVER discovery with server id 0's prefix (what
     ROS_DISCOVERY_SERVER's first entry names), the clients' 3 s lease, and
     4 MB socket buffers: with the system's 208 kB the server's socket dropped
     4 041 datagrams while 100 clients started (ss -uanpm), which reliability
     had to repeat; with these the same start dropped none and the team was
     matched in 3.8-4.3 s instead of 4.9 s (docs/deploy.md). -->
<dds>
  <profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>continuum_udp_server</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="continuum_discovery_server" is_default_profile="true">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <userTransports>
          <transport_id>continuum_udp_server</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
