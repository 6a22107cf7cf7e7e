# talus-bridge: the FPGA/IO bridge of one orthosis.
device: left                 # a device of config/talus.yaml
backend: simulated           # simulated (sim-sea or sim-cable, by the device's kind in talus.yaml / the rig) | sim-sea | sim-cable | replay | udp
rate_hz: 1000                # tick rate: SensorSample out, ActuatorCommand applied

mode:
  timing: realtime           # realtime (periodic loop) | lockstep (advance when the answer arrives)
  lockstep_timeout_ms: 1000  # lockstep: advance with zero output after this long without an answer
  lockstep_wait_supervisor: true  # lockstep: also wait for the supervisor's verdict on each sample
  lockstep_resend_ms: 20     # lockstep: publish the same sample again after this long unanswered (best-effort topics; the controller answers a repeat without stepping its law)
  command_wait_ms: 0.5       # realtime: how long after publishing to wait for the answer
  catch_up_ms: 50            # realtime: a tick woken late is a missed deadline (counted); the ticks it missed then run back to back, up to this far behind, so the bridge keeps 1 tick per period; further behind they are skipped

realtime:                    # one policy for bridge, controller, supervisor (services/include/talus/realtime.hpp)
  sched_fifo: auto           # auto: SCHED_FIFO where this user may (root, CAP_SYS_NICE, RLIMIT_RTPRIO), else one note; true; false
                             # (the tests run with TALUS_REALTIME=off; measured effect: docs/performance.md)
  priority: 80               # the 1 kHz tick: above the controller (75) and the supervisor (70)
  middleware_priority: 70    # Fast DDS's threads (receive, events): below the tick, above every normal process
  cpu: -1                    # -1: no pinning
  lock_memory: false

# The bridge's own safety layer (independent of the supervisor). Output is zero unless the
# supervisor's newest status is ARMED and fresh, a valid command is fresh, and the hardware
# e-stop is released.
safety:
  command_watchdog_ms: 5            # no valid command for this long -> zero output
  max_command_age_samples: 3        # a command must answer one of the last 3 samples
  supervisor_timeout_ms: 50         # SafetyStatus older than this -> zero (dead-man)
  duplicate_check_ms: 1000          # at start, listen this long for another bridge of this device (any host): refuse if one runs; 0 = no check
  assume_armed_for_tests: false     # TEST ONLY: stand in for an ARMED supervisor. Never in production.
  # The hardware clamp is the device's drive: per device kind (the device's kind in talus.yaml or
  # the rig picks one). Larger commands are clamped and counted; implausible ones rejected outright.
  # Checked at start-up against the controller's saturation and the supervisor's limits (below
  # them is a contradiction) and the plant file's drive rating (above it is one): services/src/limits.cpp.
  series_elastic:
    hardware_current_limit_a: 5.0   # NI 9505 on a 24 V 5 A supply (thesis ch. 5) = plant/sim-sea.yaml drive.current_limit_a
    reject_above_a: 15.0
  cable:
    hardware_current_limit_a: 10.0  # the cable law's saturation (controller/switched-cable.yaml actuator.current_limit_a);
                                    # below the ESCON 50/5's 15 A peak (plant/sim-cable.yaml drive.peak_current_a) and the
                                    # GP 42 C gearhead's 4.5 N m intermittent torque (11.5 A at 12:1, 81 %, 40.4 mN m/A)
    reject_above_a: 15.0            # the drive's peak: more is not a command this device can mean

sim_sea:                            # the thesis's series-elastic orthosis (docs/backends/sim-sea.md)
  preset: realistic                 # thesis (eq. 4.1-4.2 only) | realistic (all fidelity layers)
  plant_file: plant/sim-sea.yaml    # every plant and sensor parameter, per preset, with sources
  subject_weight_kg: 58             # the default subject: Table 7.3's subject 2 (58 kg, treadmill at 1.7 km/h)
  strides:
    period_s: 1.4925                # [s], 0.5-2.0: 0.67 Hz, Table 7.3's stride (thesis Table 6.1: 0.7 and 1.0; treadmill 0.6-1.0 Hz)
    variability_cv: 0.0             # > 0: stride-to-stride variation (coefficient of variation)
  seed: 1
  start_at_rest: true
  disturbance: true                 # ground-reaction disturbance d(t) of thesis eq. 4.2 (Appendix C `cog` fit)
  disturbance_scale: 1.0            # fraction of d(t) at the heel (App. C grfconst = 1); with the wearer the spring carries only what their ankle does not
  disturbance_sampling: substep     # substep (physical) | tick (held per tick, as talus-sim and Appendix C)
  hardware_estop_file: ""           # simulated e-stop input: active while this file exists
  layers:                           # override the preset's layers
    wearer: true                    # the subject walks in the orthosis (the realistic preset's default; false: the orthosis alone, a bench)

sim_cable:                          # the IFAC 2024 cable orthosis on a virtual human (docs/backends/sim-cable.md)
  plant_file: plant/sim-cable.yaml  # every plant and sensor parameter, with sources
  seed: 1
  gait:
    mean_stride_period_s: 1.1       # self-selected treadmill walking (~0.9 strides/s)
    stride_cv: 0.03                 # stride-to-stride variability
  hardware_estop_file: ""

udp:                                # an FPGA/microcontroller streaming TSF1 frames (docs/backends/udp.md, docs/udp-frames.md)
  bind_address: 127.0.0.1           # local IPv4 address SensorFrames arrive on (the NIC facing the device, or 0.0.0.0)
  bind_port: 27001
  device_address: 127.0.0.1         # the device: CommandFrames go here; frames from any other address are refused
  device_port: 27002                # the device's command port (talus-udp-emulator --port)
  device_timeout_ms: 20             # no valid frame for this long: "device silent", disabled zero-current commands
  receive_buffer_kb: 1024           # socket receive buffer (capped by net.core.rmem_max)

replay:                             # a recorded trial fed back open loop (docs/backends/replay.md)
  file: ""                          # .csv (SensorSample fields by IDL path) or .mcap; relative to this file's folder
  loop: false                       # true: start over at the end; false: the bridge stops at "end of recording"
