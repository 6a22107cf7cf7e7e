# Three lab machines (docs/deployment.md): the bridge on the rig's real-time computer next to
# the FPGA, the controller on a second machine, supervisor + recorder + dashboard on the
# operator's station. Multicast is often blocked in labs: discovery through a Fast DDS
# discovery server on the operator's station, with a backup on the control machine.
# On each machine: ./talus launch deploy/three-host --host <its name>
name: three-host
domain_id: 0
system: talus.yaml
devices: [left]
discovery:
  mode: server
  servers:
    - host: operator          # primary (server id 0)
      port: 11811
    - host: control           # backup (server id 1): discovery goes on while the primary is down
      port: 11811
max_clock_offset_ms: 2        # chrony on the lab network keeps them well within 1 ms
require_heartbeats: [supervisor, bridge, controller]
hosts:
  - name: rig
    address: 10.10.0.11
    interface: enp3s0
    processes:
      - name: bridge-left
        program: talus-bridge
        device: left
        config: bridge.yaml
        restart: on-failure
        restart_delay_s: 2
        realtime: true        # SCHED_FIFO and mlockall allowed (bridge.yaml realtime:)
        cpus: [3]
  - name: control
    address: 10.10.0.12
    interface: enp3s0
    processes:
      - name: controller-left
        program: talus-controller
        device: left
        config: controller.yaml
        restart: on-failure
        realtime: true
        cpus: [3]
  - name: operator
    address: 10.10.0.13
    interface: enp0s31f6
    processes:
      - name: recorder
        program: talus-record
        args: ["--output-dir", "${TRIAL_DIR}", "--trial", "three-host", "--operator", "talus-launch"]
        record: true
        restart: on-failure
      - name: supervisor
        program: talus-supervisor
        config: safety.yaml
        restart: on-failure
      - name: dashboard
        program: talus-dashboard
        args: ["--trials-dir", "${TRIAL_DIR}/.."]
        optional: true
        restart: always
        cpu_quota_percent: 50
