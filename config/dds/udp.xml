<?xml version="1.0" encoding="UTF-8"?>
<!-- UDPv4 only (no shared memory): for processes on several hosts or in containers, where shared
     memory is not shared. Simple discovery by multicast on the hosts' network. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>armloop_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="armloop">
      <rtps>
        <userTransports><transport_id>armloop_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <!-- No shared memory means no data-sharing either (Fast DDS uses it between processes of
         one host whatever the transport): a writer killed while it notified its readers left
         the notification mutex locked, and the next reader to lock it aborted (boost
         interprocess_exception, "owner died without unlocking"; docs/faults.md). -->
    <data_writer profile_name="armloop">
      <qos><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_writer>
    <data_reader profile_name="armloop">
      <qos><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>
  </profiles>
</dds>
