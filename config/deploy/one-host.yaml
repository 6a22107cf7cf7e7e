# One machine runs everything: what `./talus demo` starts (config/launch/demo.yaml), as a
# deployment (`./talus launch deploy/one-host --host local`, `./talus deploy ... --systemd DIR`).
# Reference: docs/deployment.md. Paths (system:, config:) are relative to the config folder.
name: one-host
domain_id: 0                  # TALUS_DOMAIN_ID or --domain override it
system: talus.yaml
devices: [left]
discovery:
  mode: multicast             # multicast | server (servers: [{host, port}], first = primary)
max_clock_offset_ms: 5        # heartbeats whose clock is further off are reported (status)
require_heartbeats: [supervisor, bridge, controller]
hosts:
  - name: local
    address: 127.0.0.1
    interface: lo
    processes:
      - name: recorder
        program: talus-record
        args: ["--output-dir", "${TRIAL_DIR}", "--trial", "demo", "--subject", "simulated",
               "--operator", "talus-launch"]
        optional: true
        record: true
      - name: supervisor
        program: talus-supervisor
        config: safety.yaml
        restart: on-failure   # restarts into a latched trip: the operator resets and arms
      - name: dashboard
        program: talus-dashboard
        args: ["--trials-dir", "${TRIAL_DIR}/.."]
        optional: true
      - name: bridge-left
        program: talus-bridge
        device: left
        config: bridge.yaml
        restart: on-failure   # only into a DISARMED system; never re-armed by the launcher
      - name: controller-left
        program: talus-controller
        device: left
        config: controller.yaml
        restart: on-failure
