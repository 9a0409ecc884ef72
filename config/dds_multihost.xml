<?xml version="1.0" encoding="UTF-8" ?>
<!-- Multi-host Fast DDS profile: UDPv4 on every interface and nothing else, for
     a team spread over machines, containers or network namespaces
     (docs/deploy.md). Shared memory is off (no SHM transport; the programs never use
     data-sharing, docs/topics.md),
     so every sample crosses the network even between processes that happen to
     share a host; discovery is the standard multicast SPDP on the domain's
     ports. Load it with FASTRTPS_DEFAULT_PROFILES_FILE=config/dds_multihost.xml
     or each program's dds-profile command-line option. -->
<dds>
  <profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>continuum_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="continuum_multihost" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>continuum_udp</transport_id>
        </userTransports>
        <!-- The builtin transports would add SHM back. -->
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- As in dds_localhost.xml: a dead process is noticed in 3 s, not 20. -->
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
