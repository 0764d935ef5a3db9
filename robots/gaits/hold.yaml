# Hold every joint at the robot's pose (the rest test and the bench).
name: hold
period: 7
entries:
  - {modules: "*", position_deg: 0}
