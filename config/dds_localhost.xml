<?xml version="1.0" encoding="UTF-8" ?>
<!-- Localhost-only Fast DDS profile: the default for tests and single-machine
     runs. UDP bound to 127.0.0.1 (nothing leaves the machine), discovery by
     SPDP multicast on loopback. No shared-memory transport: on this 2-core
     machine UDP on loopback is faster (the paper's five-agent lockstep flight
     at 15-18x real time against 11-15x with SHM, the 50-agent team at 1.33x
     against 0.97x), and with 100 participants the SHM transport's port queues
     overflow during discovery (SharedMemTransport::push_discard) so that the
     team never finished matching (docs/architecture.md). Load it with
     FASTRTPS_DEFAULT_PROFILES_FILE=config/dds_localhost.xml (continuum-launch
     does this for its children). -->
<dds>
  <profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>continuum_udp_localhost</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="continuum_localhost" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>continuum_udp_localhost</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- Shorter than the 20 s default so a dead process is noticed. -->
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
