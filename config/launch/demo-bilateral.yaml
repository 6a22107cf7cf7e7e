# A bilateral demo: one bridge and one controller per leg. The devices and their kinds come from
# the rig (talus.yaml's devices must then name both legs, or: --rig bilateral-mixed for the
# series-elastic orthosis left and the cable-driven one right, config/rigs/bilateral-mixed.yaml).
#   ./talus launch demo-bilateral --rig bilateral-mixed --duration 30
name: demo-bilateral
processes:
  - name: recorder
    program: talus-record
    args: ["--output-dir", "${TRIAL_DIR}", "--trial", "demo-bilateral", "--subject", "simulated", "--operator", "talus-launch"]
    optional: true
    record: true
  - name: supervisor
    program: talus-supervisor
  - name: dashboard
    program: talus-dashboard
    args: ["--trials-dir", "${TRIAL_DIR}/.."]
    optional: true
  - name: bridge-left
    program: talus-bridge
    args: ["--device", "left"]
  - name: bridge-right
    program: talus-bridge
    args: ["--device", "right"]
  - name: controller-left
    program: talus-controller
    args: ["--device", "left"]
  - name: controller-right
    program: talus-controller
    args: ["--device", "right"]
require_heartbeats: [supervisor, bridge, controller]
arm: true
security: false
