# The demo: the whole system on the simulated orthosis, on this host. `--rig cable` runs the
# IFAC 2024 cable-driven device instead (config/rigs/cable.yaml): the same processes, each
# taking its device's kind from the rig. The law is controller.yaml's for that kind (every
# ControllerState in the recording carries it), so the recorder is not told one.
# Each process is started in order; `optional: true` ones are skipped with a note if not built.
name: demo
processes:
  - name: recorder
    program: talus-record
    args: ["--output-dir", "${TRIAL_DIR}", "--trial", "demo", "--subject", "simulated",
           "--operator", "talus-launch"]
    optional: true
    record: true          # dropped by --no-record
  - name: supervisor
    program: talus-supervisor
  - name: dashboard       # the operator's page; talus-launch prints its URL
    program: talus-dashboard
    args: ["--trials-dir", "${TRIAL_DIR}/.."]
    optional: true
  - name: bridge-left
    program: talus-bridge
    args: ["--device", "left"]
  - name: controller-left
    program: talus-controller
    args: ["--device", "left"]
# Processes whose heartbeat must be seen before the launcher asks to arm.
require_heartbeats: [supervisor, bridge, controller]
arm: true                 # the launcher sends OPERATOR_ARM once everything is up
security: false           # DDS Security (docs/security.md); off for the demo on one machine
