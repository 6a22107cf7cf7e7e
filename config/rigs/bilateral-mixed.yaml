# Rig profile: a bilateral rig, the thesis's series-elastic orthosis on the left leg and the
# IFAC 2024 cable-driven one on the right. Each process picks its device's section by kind
# (bridge.yaml safety.<kind>, backend `simulated`; controller.yaml law / cable_law; safety.yaml
# series_elastic / cable). Run it with config/launch/demo-bilateral.yaml:
#   ./talus launch demo-bilateral --rig bilateral-mixed
description: series-elastic left, cable-driven right
devices:
  - name: left
    kind: series_elastic
  - name: right
    kind: cable
