# A bilateral rig: left and right orthoses, a bridge next to each side's FPGA, both controllers
# on one machine, one supervisor for both (docs/deployment.md). The supervisor's state is one
# for the rig: a trip on either side zeroes both sides' output.
name: bilateral
domain_id: 0
system: deploy/bilateral-talus.yaml
devices: [left, right]
discovery:
  mode: multicast
max_clock_offset_ms: 2
require_heartbeats: [supervisor, bridge, controller]
hosts:
  - name: rig-left
    address: 10.10.0.21
    interface: enp3s0
    processes:
      - name: bridge-left
        program: talus-bridge
        device: left
        config: bridge.yaml
        restart: on-failure
        realtime: true
        cpus: [3]
  - name: rig-right
    address: 10.10.0.22
    interface: enp3s0
    processes:
      - name: bridge-right
        program: talus-bridge
        device: right
        config: bridge.yaml
        restart: on-failure
        realtime: true
        cpus: [3]
  - name: control
    address: 10.10.0.23
    interface: enp3s0
    processes:
      - name: controller-left
        program: talus-controller
        device: left
        config: controller.yaml
        restart: on-failure
        realtime: true
        cpus: [2]
      - name: controller-right
        program: talus-controller
        device: right
        config: controller.yaml
        restart: on-failure
        realtime: true
        cpus: [3]
  - name: operator
    address: 10.10.0.24
    interface: enp0s31f6
    processes:
      - name: recorder
        program: talus-record
        args: ["--output-dir", "${TRIAL_DIR}", "--trial", "bilateral", "--operator", "talus-launch"]
        record: true
        restart: on-failure
      - name: supervisor
        program: talus-supervisor
        # safety.yaml as shipped: required_per_device covers both sides' bridge and controller
        restart: on-failure
      - name: dashboard
        program: talus-dashboard
        args: ["--trials-dir", "${TRIAL_DIR}/.."]
        optional: true
        restart: always
