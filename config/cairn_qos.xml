<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS 2.9 QoS profiles of cairn's components (loaded by every component; the default copy is
  compiled into the binaries, a config file may name another file with the same profile names).

  Participants:
    cairn            UDPv4 on every interface + shared memory (32 MiB segment), multicast
                     discovery; for components on one LAN.
    cairn_lan_udp    UDPv4 on every interface, no shared memory, multicast discovery (plus the
                     config's dds.initial_peers): components on separate hosts, or in network
                     namespaces of one host (which share /dev/shm, so shared memory would
                     bypass the network between them).
    cairn_loopback   one host only: UDPv4 restricted to 127.0.0.1 (which has no multicast flag, so
                     discovery uses the initial peer 127.0.0.1) + shared memory.
    cairn_udp        like cairn_loopback without shared memory (benchmarks: data over UDP).
  Endpoints (writer/reader pairs; a reader's deadline and liveliness lease must be no shorter
  than its writer's, or they do not match):
    graph, plan, schedule   RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1: a late joiner gets the latest
                            (heartbeats every 100 ms while a reader lacks a sample, so a late
                            joiner of any vendor has it within ~0.1 s; Fast DDS's default is 3 s).
                            Deadline 10 s (a silent upstream is reported), MANUAL_BY_TOPIC
                            liveliness with a 2 s lease, asserted by cairn every 0.5 s per writer
                            (a dead upstream process is reported within ~2 s). Not AUTOMATIC:
                            Fast DDS 2.9's readers assert every AUTOMATIC writer at once on any
                            participant's liveliness message, so a dead writer stayed "alive"
                            (docs/dds.md, "Liveliness"). Readers requesting MANUAL_BY_TOPIC match
                            only MANUAL_BY_TOPIC writers; ROS 2 readers (AUTOMATIC) match these.
    request                 RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1, no deadline / liveliness (any
                            client may send requests), heartbeats every 100 ms.
    cloud                   KEEP_LAST 1 (the latest cloud wins, no queue). The reader is
                            BEST_EFFORT and requests no deadline or liveliness, so it matches ROS 2
                            camera drivers (sensor-data QoS) and ROS 2 default publishers alike;
                            cairn-perception watches the cloud rate itself.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- UDP socket buffers sized for camera clouds: a best-effort 640 x 480 PointCloud2 (3-10 MB)
           arrives as one burst of fragments and is lost when the receive buffer overflows (the
           default is the kernel's 208 KiB). Linux caps a request at net.core.rmem_max /
           wmem_max (and gives twice the capped value); the components check the caps at start
           and warn (socket_buffer_capped). docs/dds.md says what to set. -->
      <transport_descriptor>
        <transport_id>cairn_udp_loopback</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>8388608</sendBufferSize>
        <receiveBufferSize>16777216</receiveBufferSize>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>cairn_udp_any</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>8388608</sendBufferSize>
        <receiveBufferSize>16777216</receiveBufferSize>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <!-- Shared memory with room for a whole Kinect cloud (640 x 480 x 20 bytes = 6 MB): with
           the default 512 KiB segment the fragments of one cloud overflow it and a best-effort
           reader loses the sample. The segment is sparse: memory is used as it is written. -->
      <transport_descriptor>
        <transport_id>cairn_shm</transport_id>
        <type>SHM</type>
        <segment_size>33554432</segment_size>
        <port_queue_capacity>1024</port_queue_capacity>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="cairn">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>cairn_udp_any</transport_id>
          <transport_id>cairn_shm</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="cairn_lan_udp">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>cairn_udp_any</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="cairn_loopback">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>cairn_udp_loopback</transport_id>
          <transport_id>cairn_shm</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
            <locator>
              <udpv4><address>127.0.0.1</address></udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="cairn_udp">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>cairn_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
            <locator>
              <udpv4><address>127.0.0.1</address></udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- graph / plan / schedule: the latest result per topic, kept for late joiners. -->
    <data_writer profile_name="cairn_result_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>10</sec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>2</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="cairn_result_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>10</sec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>2</sec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <data_writer profile_name="cairn_request_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="cairn_request_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <data_writer profile_name="cairn_cloud_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="cairn_cloud_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- visualization_msgs/MarkerArray for RViz 2 / Foxglove: RViz 2's default marker
         subscription (reliable, volatile) matches; a late display gets the last array. -->
    <data_writer profile_name="cairn_marker_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
  </profiles>
</dds>
