<?xml version="1.0" encoding="UTF-8"?>
<!-- armloop's default transports: Fast DDS's built-in shared memory (same host) and UDPv4
     (everything else), simple discovery by multicast. For one machine. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="armloop">
      <rtps>
        <!-- Up to 32 addresses kept per remote participant and endpoint (Fast DDS keeps 4): a
             plant or supervisor host on more networks than that (one segment per joint,
             container bridges) announces them all, and a peer that kept only the first 4 could
             not reach it on the others (docs/multi-host.md). -->
        <allocation>
          <remote_locators>
            <max_unicast_locators>32</max_unicast_locators>
            <max_multicast_locators>4</max_multicast_locators>
          </remote_locators>
        </allocation>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
