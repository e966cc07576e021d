<?xml version="1.0" encoding="UTF-8"?>
<!-- armloop's default transports: Fast DDS's built-in shared memory (same host) and UDPv4
     (everything else), simple discovery by multicast. For one machine. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="armloop">
      <rtps>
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
