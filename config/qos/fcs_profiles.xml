<?xml version="1.0" encoding="UTF-8" ?>
<!--
  FCS QoS contract (SPEC §9). Every service loads this file explicitly, unless
  FASTRTPS_DEFAULT_PROFILES_FILE names another one (which must define the same profile names).
  Durations are <sec> + <nanosec>. The realtime loop runs at 1 kHz (1 ms period); lockstep runs
  as fast as the chain answers, so its loop profiles carry no deadline.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- Loopback only, UDP only. Shared memory (the SHM transport and data sharing) is left out on
         purpose: its segments are guarded by interprocess mutexes, so a service that is killed or
         stopped (SIGSTOP) while holding one blocks every other service (the failure the
         fail-safe and the stall detection exist to survive). Through the kernel's loopback a dead
         peer costs nothing but its samples. Discovery is unicast to the local ports of the first
         maxInitialPeersRange participants of the domain (5 services plus tools). -->
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>fcs_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>16</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="fcs_participant">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>fcs_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <!-- A silent participant is dropped after this lease. -->
            <leaseDuration>
              <sec>10</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- Loop topics (aircraft_state, reference, virtual_command, surface_command, surface_state)
         in lockstep: reliable, keep-last, no deadline (the plant's step timeout covers stalls).
         The writer's depth is how far back a reader that lost a datagram can still be repaired:
         the loop waits for its own readers, not for a recorder, so at the fastest lockstep rate
         (about 5000 steps/s) 1024 samples are four heartbeat periods (below) of a recorder's lag.
         The reader's depth absorbs bursts from a misbehaving writer so that a valid sample of the
         step is never displaced before it is taken. -->
    <data_writer profile_name="fcs_loop_writer_lockstep">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1024</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- A lost sample (a lossy link) is repaired after the next heartbeat: every 50 ms, so that
           lockstep rides out packet loss well inside lockstep_step_timeout_ms (the default, 3 s,
           made a 10 % loss link stall the chain). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>50000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="fcs_loop_reader_lockstep">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- Loop topics in realtime: reliable, keep-last, deadline = 5 loop periods (5 ms).
         A missed deadline on surface_command starts the actuator_bank fail-safe. -->
    <data_writer profile_name="fcs_loop_writer_realtime">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>5000000</nanosec>
          </period>
        </deadline>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
    </data_writer>
    <data_reader profile_name="fcs_loop_reader_realtime">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>5000000</nanosec>
          </period>
        </deadline>
      </qos>
    </data_reader>

    <!-- fcs/virtual_command: the loop profiles above plus EXCLUSIVE ownership, so that two
         controllers can publish it (the hot standby started by deploy/launch.sh) and every
         reader takes the samples of one only: the live writer of the highest ownership strength
         (config/services.yaml controller.ownership_strength_*, set by fcs-controller; 0, the
         default, outranks neither). Ownership moves to the standby when the primary misses a
         reader's deadline (realtime: 5 ms, as the other loop topics) or its liveliness lapses: the
         realtime writer asserts liveliness with every sample (MANUAL_BY_TOPIC) and a lease of 20 ms,
         so that readers without a deadline (fcs-record) also move on. Every reader of the topic must
         ask for EXCLUSIVE too: a SHARED reader or writer does not match (incompatible QoS).
         The realtime reader is BEST_EFFORT (the writers stay RELIABLE, which a best-effort reader
         matches): a reliable reader does not acknowledge the samples ownership made it drop, asks
         for them again, and holds the new owner's samples back until that repair is done (measured:
         47 ms after the kill instead of a few). A realtime reader acts on the newest command anyway. -->
    <data_writer profile_name="fcs_command_writer_lockstep">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1024</depth>  <!-- as fcs_loop_writer_lockstep: a recorder's repairs -->
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <ownership>
          <kind>EXCLUSIVE</kind>
        </ownership>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- A lost sample (a lossy link) is repaired after the next heartbeat: every 50 ms, so that
           lockstep rides out packet loss well inside lockstep_step_timeout_ms (the default, 3 s,
           made a 10 % loss link stall the chain). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>50000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="fcs_command_reader_lockstep">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <ownership>
          <kind>EXCLUSIVE</kind>
        </ownership>
      </qos>
    </data_reader>
    <data_writer profile_name="fcs_command_writer_realtime">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <ownership>
          <kind>EXCLUSIVE</kind>
        </ownership>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>5000000</nanosec>
          </period>
        </deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration>
            <sec>0</sec>
            <nanosec>20000000</nanosec>
          </lease_duration>
        </liveliness>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
    </data_writer>
    <data_reader profile_name="fcs_command_reader_realtime">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <ownership>
          <kind>EXCLUSIVE</kind>
        </ownership>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>5000000</nanosec>
          </period>
        </deadline>
      </qos>
    </data_reader>

    <!-- fault_command and surface_health: reliable, transient-local, keyed by surface (one
         instance each, last value kept), so a late or restarted service learns the active faults. -->
    <!-- fcs/event: every event kept for late joiners (the monitor, a recorder started late), up to 256 per writer. -->
    <data_writer profile_name="fcs_event_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>256</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="fcs_event_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>256</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
    <data_writer profile_name="fcs_surface_keyed_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <!-- A lost fault command or health sample is repaired at the next heartbeat: within 100 ms,
           not the Fast DDS default of 3 s, so that a fault injected over a lossy link applies at once
           and a writer's wait for acknowledgments ends soon. -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="fcs_surface_keyed_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- parameter_value: as the surface-keyed topics, one instance per tunable key of a service (an
         FDIR with its watches has more than the 10 Fast DDS allows by default): room for 256 keys. -->
    <data_writer profile_name="fcs_parameter_value_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>32</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <!-- Readers (fcs-param, the bridge) hear every service's keys: room for 1024. -->
    <data_reader profile_name="fcs_parameter_value_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- service_status: reliable, transient-local, keyed by service, with a manual-by-topic
         liveliness lease of 2 s: each service asserts it by publishing its status (every
         status_period_ms of config/services.yaml), so a service that stops working is noticed. -->
    <data_writer profile_name="fcs_status_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration>
            <sec>2</sec>
            <nanosec>0</nanosec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </announcement_period>
        </liveliness>
      </qos>
      <!-- A lost status sample (UDP loopback drops under load) is repaired at the next heartbeat:
           often enough that a final FINISHED is repaired within final_status_ack_timeout_ms
           (config/services.yaml), before its writer exits (the Fast DDS default is 3 s). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="fcs_status_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration>
            <sec>2</sec>
            <nanosec>0</nanosec>
          </lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- fcs-replay's writers of the loop topics: each the live writer's profile (the same ownership,
         deadline and liveliness the services' readers ask for) with keep-all history, so that a
         write blocks (up to a second) rather than overwrite a sample a reader has not acknowledged
         when a reader falls behind a fast replay. Its comparison readers take fcs-record's. -->
    <data_writer profile_name="fcs_replay_loop_writer_lockstep">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_samples_per_instance>1000</max_samples_per_instance>
          <allocated_samples>100</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
            <nanosec>0</nanosec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>50000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_writer profile_name="fcs_replay_command_writer_lockstep">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_samples_per_instance>1000</max_samples_per_instance>
          <allocated_samples>100</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
            <nanosec>0</nanosec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <ownership>
          <kind>EXCLUSIVE</kind>
        </ownership>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>50000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_writer profile_name="fcs_replay_loop_writer_realtime">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_samples_per_instance>1000</max_samples_per_instance>
          <allocated_samples>100</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
            <nanosec>0</nanosec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>5000000</nanosec>
          </period>
        </deadline>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
    </data_writer>
    <data_writer profile_name="fcs_replay_command_writer_realtime">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_samples_per_instance>1000</max_samples_per_instance>
          <allocated_samples>100</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
            <nanosec>0</nanosec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <ownership>
          <kind>EXCLUSIVE</kind>
        </ownership>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>5000000</nanosec>
          </period>
        </deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration>
            <sec>0</sec>
            <nanosec>20000000</nanosec>
          </lease_duration>
        </liveliness>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
    </data_writer>

    <!-- fcs-record: every sample kept until taken (keep-all; room for 60 s at 1 kHz per loop topic,
         1000 samples per surface or service on the keyed topics), no deadline and automatic
         liveliness, which every FCS writer's offer satisfies in either mode. -->
    <!-- aircraft_state, reference, surface_command, surface_state -->
    <data_reader profile_name="fcs_recorder_loop_reader">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>60000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>60000</max_samples_per_instance>
          <allocated_samples>1024</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- virtual_command: EXCLUSIVE ownership, as its writers -->
    <data_reader profile_name="fcs_recorder_command_reader">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>60000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>60000</max_samples_per_instance>
          <allocated_samples>1024</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <ownership>
          <kind>EXCLUSIVE</kind>
        </ownership>
      </qos>
    </data_reader>
    <!-- surface_health, fault_command, service_status: transient-local, keyed -->
    <!-- fcs/event: keep-all, reliable, transient-local (the events before the recorder joined too). -->
    <data_reader profile_name="fcs_recorder_event_reader">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
    <data_reader profile_name="fcs_recorder_keyed_reader">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
          <allocated_samples>1024</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
