# Best-known millipede controller (paper Fig. 1(d)): every leg turns
# continuously the way that pushes forward for its side; spine and feet hold.
# xleg and yleg face opposite ways (north +x / -x), so equal world-frame
# rotation needs opposite joint speeds. 60 deg/s = the ATRON maximum.
name: millipede-best
period: 7
entries:
  - {modules: "*", position_deg: 0}
  - {modules: "xleg*", velocity_dps: 60}
  - {modules: "yleg*", velocity_dps: -60}
