%YAML 1.1
---
# input-decks/double-pendulum.xml written in YAML (Teuchos' YAML reader): a
# planar double pendulum of two slender rods (1 m, 1 kg), released from rest.
# Numbers that are doubles are written with a decimal point: YAML types them
# by their text, and 1 is an int where Catena wants a double array.
Catena:
  Title: double pendulum
  Model:
    Gravity: [0.0, 0.0, -9.81]
    Bodies:
      upper:
        Mass: 1.0
        Center of Mass: [0.0, 0.0, -0.5]
        Inertia: [0.0833, 0.0833, 0.001, 0.0, 0.0, 0.0]
      lower:
        Mass: 1.0
        Center of Mass: [0.0, 0.0, -0.5]
        Inertia: [0.0833, 0.0833, 0.001, 0.0, 0.0, 0.0]
    Joints:
      shoulder:
        Type: Revolute
        Child: upper
        Axis: [0.0, 1.0, 0.0]
        Initial Position: [2.0]
      elbow:
        Type: Revolute
        Parent: upper
        Child: lower
        Axis: [0.0, 1.0, 0.0]
        Position in Parent: [0.0, 0.0, -1.0]
        Initial Position: [0.5]
  Time Integration:
    Final Time: 10.0
    Absolute Tolerance: 1.0e-11
    Relative Tolerance: 1.0e-11
