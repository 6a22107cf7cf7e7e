# Talus system configuration, read by every process before anything else.
# Unknown keys, wrong types and out-of-range values stop the process with file:line.

# DDS domain. TALUS_DOMAIN_ID in the environment, or --domain, overrides it.
domain_id: 0

# Fast DDS XML profiles (relative to this file) and the participant profile in it.
dds_profiles: fastdds_profiles.xml
participant_profile: talus_participant

# trace | debug | info | warn | error | critical | off  (--log-level overrides)
log_level: info

# The orthoses of this rig. Each device gets its own topics talus/<name>/...
# name: left | right;  kind: series_elastic (thesis) | cable (IFAC 2024)
devices:
  - name: left
    kind: series_elastic

# DDS Security (docs/security.md): authentication (PKI-DH), access control per process identity,
# AES-GCM encryption. Off for the demo on one machine. `dir` (relative to this file) is what
# `./talus security init DIR` created; check it with `./talus security check`.
# TALUS_SECURITY=on|off and TALUS_SECURITY_DIR override these; a launch manifest's `security:` too.
security:
  enabled: false
  dir: security
