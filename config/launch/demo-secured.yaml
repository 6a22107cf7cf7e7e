# The demo with DDS Security on: every process authenticated, access-controlled and encrypted
# with the identities in security.dir of talus.yaml (`./talus security init config/security`).
# Each process is started in order; `optional: true` ones are skipped with a note if not built.
name: demo-secured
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
security: true            # DDS Security: run `./talus security init config/security` first (docs/security.md)
