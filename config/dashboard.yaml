# talus-dashboard: the operator's web page (docs/dashboard.md).
dashboard:
  listen:
    address: 127.0.0.1      # this host only; a lab network: the host's address (and TLS below)
    port: 8080              # 0: any free port (printed at start)
  tls:
    enabled: false
    certificate: ""         # PEM certificate chain; relative to this folder
    private_key: ""         # PEM private key
  users_file: dashboard_users.yaml   # operators (./talus dashboard-user add NAME); relative to this folder
  trials_dir: trials        # review mode lists *.mcap below it (relative to the working directory)
  web_root: ""              # "": the page built into the build tree
  login:
    session_idle_s: 1800    # a session ends after this long unused
    session_max_s: 43200    # and this long after login
    free_attempts: 3        # failed logins per operator and per client address before delays start
    delay_s: 1              # then 1, 2, 4, ... s between attempts
    delay_max_s: 60
  plot:
    window_s: 10            # live plots show the last 10 s
    columns: 1000           # min/max columns over that window (10 ms each = 10 samples at 1 kHz)
    frame_hz: 30            # plot frames per second to each page
  health:
    stale_ms: 500           # heartbeats are 10 Hz: a process silent this long is shown red
    max_clock_offset_ms: 5  # a process whose host clock is further off than this is flagged (as deploy manifests' max_clock_offset_ms)
  clients:
    max: 128                # WebSocket clients at once (page + Foxglove)
    queue_frames: 64        # per client; plot frames and Foxglove samples beyond it are dropped
    queue_bytes: 4194304
    max_message_bytes: 4096 # a bigger message from a client closes that client
  requests:
    resend_ms: 250          # an operator request is resent (same id) until the supervisor answers
    timeout_ms: 3000        # then the page is told it failed
  review:
    max_samples: 4000000    # per series held in memory for one trial
    csv_max_rows: 2000000
