# talus.yaml of the bilateral rig (config/deploy/bilateral.yaml): left and right orthoses.
domain_id: 0
dds_profiles: ../fastdds_profiles.xml
participant_profile: talus_participant
log_level: info
devices:
  - name: left
    kind: series_elastic
  - name: right
    kind: series_elastic
security:
  enabled: false
  dir: ../security
