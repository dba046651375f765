# geotrajd configuration. Every key is optional: a missing key takes the default shown.
# Command-line --db and --lcm-url override `database` and `lcm_url`.

# The SQLite database file (created and migrated on first start).
database: /var/lib/geotraj/geotraj.sqlite

# LCM URL. recv_buf_size enlarges the kernel receive buffer (capped by net.core.rmem_max);
# ttl=0 keeps the multicast on this machine.
lcm_url: "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"

# Channel names (lcmtypes/channels.md).
channels:
  imu: GEOTRAJ_IMU
  dgps: GEOTRAJ_DGPS
  mission: GEOTRAJ_MISSION
  trajectory: GEOTRAJ_TRAJECTORY
  solution: GEOTRAJ_SOLUTION
  status: GEOTRAJ_STATUS

recorder:
  # A recording mission that receives nothing for this long (s, wall time) closes by itself.
  auto_close_s: 30
  # The service's queue between the LCM thread and the database writer, messages.
  queue_capacity: 200000
  # LCM's own queue per subscription, messages (LCM's default of 30 drops silently).
  lcm_queue_capacity: 100000
  # The writer commits at least this often, ms (at most 200).
  flush_interval_ms: 100
  # Interval of the status_t heartbeat, s.
  heartbeat_s: 1
  # Who may speak (README, "Who may speak"): LCM multicast authenticates no one, and these
  # names are what a message says of itself; ttl=0 above is the boundary against intent.
  # The platforms (imu_t / dgps_t / mission_t source) whose samples and missions are recorded;
  # [] records every platform. Others are dropped and counted (source_not_allowed).
  sources: []
  # The names that may send mission_t: the platforms' flight management for OPEN, CLOSE and
  # ABORT (the platform's name; it must be in `sources` too) and the requesters of REPROCESS
  # (`geotraj process --as NAME`, by default the user's login name); [] lets every name.
  # Others are dropped and counted (control_not_allowed). E.g. [D-GEOT, D-GEOA, alice].
  control_sources: []

worker:
  # Process closed missions in this service (false: only record; jobs wait in the queue).
  enabled: true
  # How often an idle worker looks for a queued job, ms.
  poll_interval_ms: 200

log:
  # trace, debug, info, warning, error, critical, off
  level: info
  # Also log to this file (empty: stderr only, which systemd sends to the journal).
  file: ""

# Engine settings of every job (keys of adjust::apply_setting, as in `geotraj adjust --set`);
# a mission's own settings and a reprocess request's overrides take precedence.
engine:
  # The IMU grade's preset (navigation, tactical, mems, consumer): the noise model's starting
  # values, the sensor-error priors and the arc length (README "The smoother and the noise
  # model"); the other keys here override it. Left out: the settings below, and the presets of
  # poorer grades in turn when their solution rejects many DGPS epochs.
  # imu_grade: navigation
  sensor_errors: bias+scale
  arc_length_s: 60
  max_iterations: 20
  # The last stage, a smoother of the error state about the adjusted solution: one continuous
  # trajectory, the IMU noise in the model of the DGPS residuals (false: the arcs end to end).
  smoother: true
  # estimate: the IMU noise densities and the DGPS std factors estimated from the data (the
  # figures set here are the starting values); fixed: used as set.
  noise_model: estimate
  # The time-correlated part of the DGPS position errors (a Gauss-Markov wander, carried by the
  # smoother): std horizontal,vertical, m, at its correlation time, s; the starting values when
  # estimated. 0,0 with noise_model fixed: white DGPS errors.
  dgps_correlated_std_m: 0.005,0.01
  dgps_correlation_time_s: 60
  # Zero-velocity updates in the static periods (found from the IMU and the DGPS together): the
  # velocity observed as zero with this std per axis, m/s, every second, each with a zero
  # angular-rate update (its std from the data); 0 turns both off.
  zupt_std_mps: 0.005
  # The smoother tests lever_arm_m against the data and estimates a component only when they
  # reject it (a sign or an axis read the other way), saying so in the solution's note; false
  # holds the lever arm as set. estimate_lever_arm: true estimates all three.
  check_lever_arm: true
  # A known IMU-GNSS timing offset, ms, added to every DGPS time (a receiver whose position
  # tags are late by 20 ms takes -20); 0 (the default) for none. Within -1000 and 1000.
  gnss_time_offset_ms: 0
  # IMU gaps up to this long are bridged; a longer one starts a new arc with fresh initial
  # values, s.
  max_imu_gap_s: 1
  # Multipliers of the std of float, code-differential (FIX_DGPS) and single-point fixes;
  # fixed fixes keep theirs, FIX_NONE is never used.
  dgps_std_scale_float: 1
  dgps_std_scale_dgps: 1
  dgps_std_scale_single: 1
  # How the IMU sits in the body, applied to every IMU increment before the adjustment (so the
  # lever arm, the output attitude and the sensor errors are in the body frame FRD):
  # imu_axes names the signed sensor axis that is body forward, right, down (each of x, y, z
  # once, a rotation: determinant +1), e.g. "-y,-x,-z"; imu_mounting_deg gives roll, pitch, yaw
  # of the body relative to the sensor axes (Groves's Euler_to_CTM: C_s^b, f_b = C_s^b f_s; the
  # real walk's box is [180, 0, -90], the same as "-y,-x,-z"). Both given: the axis map first,
  # then the angles from the mapped axes into the body. Defaults: the sensor axes are the body's.
  imu_axes: "x,y,z"
  imu_mounting_deg: [0, 0, 0]
