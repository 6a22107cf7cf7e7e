# Rig profile: the IFAC 2024 cable-driven orthosis (Rubino, Manchola, Duenas; seed 002) on the
# left leg. `--rig cable` (or TALUS_RIG=cable) replaces talus.yaml's `devices:` with these; every
# other file serves every rig through its per-kind sections, so nothing else is repeated here:
#   bridge.yaml      backend: simulated -> sim-cable; safety.cable: the hardware clamp (10 A)
#   controller.yaml  cable_law: switched-cable (config/controller/switched-cable.yaml, 10 A saturation)
#   safety.yaml      cable: ankle angle and velocity, current peak, commanded current, I^2 t, tension
#   plant/sim-cable.yaml  the simulated device and virtual human (ESCON 50/5 peak 15 A)
# The current limits are checked against each other at start-up (services/src/limits.cpp).
description: IFAC 2024 cable-driven ankle orthosis, left leg
devices:
  - name: left
    kind: cable
