# talus-supervisor: limits, liveness checks and the event log. Read and validated before any
# DDS activity (unknown keys, wrong types, out-of-range values: exit 2 with file:line:key).
# What each limit means, the layer that enforces it and how a trip clears: docs/safety.md.

tick_hz: 200                  # periodic evaluation + SafetyStatus (>= 100 Hz; also at once when a sample's verdict changes it)
restart_after_crash_delay_ms: 3500  # previous run died: join DDS after its participant lease (3 s,
                              # fastdds_profiles.xml) so the shared-memory port is not a dead one
event_log: ../trials/safety-events.jsonl   # JSON lines, fsync'd; relative to this file's folder

realtime:                     # the verdict is on the reaction path (policy: bridge.yaml realtime)
  sched_fifo: auto            # auto | true | false, as bridge.yaml
  priority: 70                # below the bridge's 80 and the controller's 75
  middleware_priority: 60     # its DDS threads: above every normal process, so a CPU hog cannot starve the verdict
  cpu: -1                     # -1: no pinning
  lock_memory: false

processes:
  heartbeat_timeout_ms: 500   # heartbeats come at 10 Hz: 5 missed
  # Must send fresh, healthy heartbeats to arm; loss while ARMED trips.
  required_per_device: [bridge, controller]  # for every device of the rig (talus.yaml, or --rig); instance = the device
  required: []                # further ones, {role: bridge | controller | recorder | dashboard, instance: ...}
                              # (a bridge for every device is checked)

# Liveness here latches the state; the fast reaction to a silent controller or supervisor is the
# bridge's (5 ms command watchdog, 50 ms dead-man, bridge.yaml). So these are set above the
# scheduling hiccups of a loaded, non-real-time host (20-30 ms seen on 2 shared cores).
timing:
  sample_stale_ms: 100        # newest SensorSample older than this (100 bridge ticks)
  command_stale_ms: 100       # newest ActuatorCommand older than this
  command_max_age_samples: 100  # newest command answers a sample more than this far behind (100 ms at 1 kHz)
  dds_deadline_ms: 5           # deadline of sensor_sample and actuator_command: a gap of g between two arrivals
                              # is floor(g / 5 ms) misses (counted here, not by the DDS deadline QoS: docs/performance.md)
  dds_deadline_window_ms: 1000
  dds_deadline_misses_max: 100  # more misses of that deadline (sensor_sample, actuator_command) in the
                              # window trip: over half the periods empty. Not for a lockstep bridge (loop period 0).
  liveliness_hold_ms: 2000    # a lost DDS liveliness (heartbeat writers, 1 s lease) blocks arm/reset this long
  operator_request_max_age_ms: 2000  # ARM / RESET requests older than this are refused (never ESTOP / DISARM)

operator_requests:
  # Where ARM, RESET and SELECT_LAW may come from: this-host (this machine's addresses and
  # loopback) and/or IPv4 networks a.b.c.d/n, judged by the addresses the requester's DDS
  # participant announces (docs/security.md). ESTOP and DISARM are accepted from anyone.
  allowed_origins: [this-host]

# Thesis orthosis (Kirtas 2018): ball screw + spring, heel position measured.
series_elastic:
  ankle_angle_min_deg: -25.0  # thesis §3.2: sagittal range of the prototype -25 ... 15 deg
  ankle_angle_max_deg: 15.0
  ankle_angle_warn_band_deg: 1.0   # reference gait reaches +13.7 deg (App. C fit): band clear of it
  heel_lever_m: 0.086         # theta = -asin(z_h / L), thesis Appendix C line 133
  ankle_velocity_max_radps: 15.0   # 1.2 x the reference gait's 12.4 rad/s peak at the fastest stride (0.5 s)
  motor_current_peak_a: 6.0   # bridge/drive limit 5 A (NI 9505 on a 24 V 5 A supply, thesis ch. 5) + 1 A
  commanded_current_max_a: 5.0     # the bridge never applies more (hardware_current_limit_a)
  motor_thermal:              # maxon RE 40 150 W 24 V, no. 148877 (thesis §3.1, Fig. A.1)
    nominal_current_a: 5.77   # data sheet line 6: nominal (max. continuous) current
    winding_time_constant_s: 41.6    # data sheet line 19: thermal time constant winding
    trip_fraction: 1.0        # trip above the steady rise at the nominal current
    rearm_fraction: 0.8       # arm / reset only once cooled below this
    initial_fraction: 1.0     # at start-up assume the winding is at its max continuous temperature
  spring_deflection_max_m: 0.042   # thesis §3.1 eq. 3.3: at most 50 % of the 84 mm free length
  spring_sensor_range_m: 0.025     # 50 mm potentiometer mounted mid-travel: saturates at +-25 mm
  transmission_min_m: -0.055  # nut travel: 5 mm inside the +-60 mm stops (estimate, screw length not stated)
  transmission_max_m: 0.055
  stuck_sensor:               # spring potentiometer frozen while the nut moves
    window_ms: 50
    min_motor_travel_m: 0.001

# IFAC 2024 orthosis (Rubino et al., seed 002): Bowden cable, ankle angle and cable tension
# measured. The paper (Sec. 5) has an e-stop and software stop conditions on the ankle angle and
# the motor current, without numbers; these are the parts' data sheets and the sources named.
# Its motor: maxon EC 45 flat 70 W 24 V (no. 651615) with a 12:1 GP 42 C gearhead, ESCON 50/5 drive
# (config/plant/sim-cable.yaml, docs/backends/sim-cable.md).
cable:
  ankle_angle_min_deg: -25.0  # the cable law's software stop is +-25 deg (controller/switched-cable.yaml safety:);
  ankle_angle_max_deg: 15.0   # the supervisor keeps the thesis's -25 ... 15 deg sagittal range (reference gait up to +13.7 deg, App. C fit)
  ankle_angle_warn_band_deg: 1.0
  ankle_velocity_max_radps: 15.0   # as the series-elastic device: 1.2 x the reference gait's peak at a 0.5 s stride
  motor_current_peak_a: 11.0  # measured |I|: the bridge's 10 A clamp + 1 A (as the series-elastic device's 5 + 1 A)
  commanded_current_max_a: 10.0    # = the law's saturation (switched-cable.yaml actuator.current_limit_a) = the bridge's clamp
  motor_thermal:              # maxon EC 45 flat 70 W 24 V, no. 651615 (catalogue data sheet)
    nominal_current_a: 3.29   # data sheet line 6: nominal (max. continuous) current
    winding_time_constant_s: 43.1    # data sheet line 19: thermal time constant winding
    trip_fraction: 1.0
    rearm_fraction: 0.8
    initial_fraction: 1.0
  cable_tension_max_n: 400.0  # 90 % of the 445 N (100 lbf) Omega inline load cell range (plant: load_cell_gain_v_per_n)
  stuck_sensor:               # load cell frozen while the motor turns
    window_ms: 50
    min_motor_travel_rad: 1.0
