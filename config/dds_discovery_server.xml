<?xml version="1.0" encoding="UTF-8" ?>
<!-- The discovery server's own profile: continuum-launch with its discovery-server option
     (chosen for teams of more than 20 agents, docs/deploy.md) starts fast-discovery-server
     with -x and this file (the address and port stay its -l and -p). SERVER discovery with
     server id 0's prefix (what ROS_DISCOVERY_SERVER's first entry names), the 20 s lease its
     clients announce too (dds::kServerClientMinLease_s: a client whose lease expires at the
     server loses its endpoints there for good), and 4 MB socket buffers: with the system's
     208 kB the server's socket dropped datagrams while 100 clients started, which reliability
     had to repeat (docs/deploy.md). -->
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
            <leaseDuration><sec>20</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
