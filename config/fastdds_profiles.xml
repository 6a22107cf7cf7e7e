<?xml version="1.0" encoding="UTF-8"?>
<!--
  Talus DDS profiles (Fast DDS 2.9 XML). One named QoS profile per topic class; the
  runtime (services/, talus::dds) picks the profile by class, so no process sets QoS in code.

  class      writer / reader              used by
  sensor     best-effort, keep-last 1     SensorSample          1 kHz, newest wins
             (no DDS deadline: the supervisor counts the 5 ms deadline from arrival gaps,
             safety.yaml timing.dds_deadline_ms; Fast DDS re-arms its deadline timer on
             every sample, 60-70 us of CPU per tick in bridge and controller)
  command    as sensor                    ActuatorCommand       1 kHz, newest wins
  state      reliable, transient-local    ControllerState       1 kHz
             writer / volatile reader
  safety     as state, deadline 50 ms     SafetyStatus          200 Hz + at once on a change
  event      reliable, transient-local,   SafetyEvent, OperatorResponse
             reader keep-last 64
  operator   reliable, VOLATILE           OperatorRequest (never replayed to late joiners)
  heartbeat  reliable, volatile,          Heartbeat             10 Hz, liveliness lease 1 s
             reader keep-last 32
  Every reliable writer keeps the last 1000 samples (1 s at 1 kHz): a reader that falls
  behind (the recorder, descheduled) is repaired from it instead of losing samples, and a
  KEEP_LAST writer never blocks, so a slow reader cannot stall the control loop. Measured
  (docs/recording.md): with 1-64 deep writers, every process stopped for 100 ms lost 1-11
  samples per stop on each reliable topic; with 1000, none, also with 400 ms recorder stops.
  Consumers' readers of state and safety are VOLATILE and keep 1: they act on live samples
  only, never on a second of history replayed to a late joiner (a stale ARMED).
  A "*.record" reader profile keeps a deep history for the recorder; a "*.replay" writer
  profile is the class's writer as talus-replay uses it (KEEP_ALL, 20 ms heartbeat).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>talus_shm</transport_id>
        <type>SHM</type>
        <!-- Larger than the defaults (512 KiB, 512 messages, ~45 ms of every topic at 1 kHz)
             so a briefly descheduled receiver does not lose samples. Measured with four 150 ms
             SIGSTOPs of talus-record under talus-record-bench (docs/recording.md): with these
             and data sharing off for the recorder's best-effort readers, the reliable topics
             lose nothing (before: 3 400-4 600 samples on all 11 topics). -->
        <segment_size>2097152</segment_size>
        <port_queue_capacity>4096</port_queue_capacity>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>talus_udp</transport_id>
        <type>UDPv4</type>
        <!-- Fast DDS 2.9 sends best-effort samples to a subscriber on the same host over UDP
             (measured: the recorder's 4 best-effort topics arrive on its UDP user socket,
             ~4 000 datagrams/s). The kernel default (212 992 B, ~50 ms of them) overflowed
             during recorder stalls: four 150 ms SIGSTOPs lost 1 838 samples, exactly the
             socket's drop counter. 4 MiB holds > 400 ms. Linux caps it at net.core.rmem_max;
             talus-record warns when that is lower (docs/recording.md). -->
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="talus_participant" is_default_profile="true">
      <rtps>
        <name>talus</name>
        <userTransports>
          <transport_id>talus_shm</transport_id>
          <transport_id>talus_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- sensor: SensorSample
         The data_sharing AUTOMATIC of the sensor and command profiles is inert in Fast DDS 2.9:
         fastddsgen 2.3 calls every struct with an enum member unbounded, and Fast DDS then
         falls back to the transports without a word. Making it real was measured and reverted
         (docs/performance.md, "Data-sharing on the 1 kHz topics"): a writer killed while it
         holds the pool's interprocess mutex terminates its readers' processes. -->
    <data_writer profile_name="sensor.writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="sensor.reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="sensor.record">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <!-- The recorder reads through the SHM transport's queue (see the SHM transport above),
             never a writer's data-sharing pool. -->
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- command: ActuatorCommand -->
    <data_writer profile_name="command.writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="command.reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="command.record">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <!-- The recorder reads through the SHM transport's queue (see the SHM transport above),
             never a writer's data-sharing pool. -->
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- state: ControllerState -->
    <data_writer profile_name="state.writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="state.reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="state.record">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- safety: SafetyStatus -->
    <data_writer profile_name="safety.writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="safety.reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
    </data_reader>
    <data_reader profile_name="safety.record">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- event: SafetyEvent, OperatorResponse -->
    <data_writer profile_name="event.writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="event.reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="event.record">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- operator: OperatorRequest. VOLATILE on purpose: an "arm" must never reach a
         supervisor that starts after it was sent. -->
    <data_writer profile_name="operator.writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="operator.reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="operator.record">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- heartbeat: Heartbeat -->
    <data_writer profile_name="heartbeat.writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="heartbeat.reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
    </data_reader>
    <data_reader profile_name="heartbeat.record">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- "*.replay": talus-replay's writers. The class's writer profile, but keeping every sample
         (KEEP_ALL: a fast replay must not overwrite reliable samples not yet acknowledged) and
         with a 20 ms reliable-writer heartbeat period. -->
    <data_writer profile_name="sensor.replay">
      <topic><historyQos><kind>KEEP_ALL</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_writer profile_name="command.replay">
      <topic><historyQos><kind>KEEP_ALL</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_writer profile_name="state.replay">
      <topic><historyQos><kind>KEEP_ALL</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_writer profile_name="safety.replay">
      <topic><historyQos><kind>KEEP_ALL</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_writer profile_name="event.replay">
      <topic><historyQos><kind>KEEP_ALL</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_writer profile_name="operator.replay">
      <topic><historyQos><kind>KEEP_ALL</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_writer profile_name="heartbeat.replay">
      <topic><historyQos><kind>KEEP_ALL</kind><depth>1000</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
  </profiles>
</dds>
