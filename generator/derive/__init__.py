"""From a RobotSpec to formulas: the elementary operations and shorthand table
(model), direct kinematics (kinematics), Jacobians, Renaud's factor and det J
(jacobian), the closed-form IK plan (ik), the CasADi model from the DH table
(numeric) and the rank and range checks built on it (geometry). `derived.Derived`
is the one frozen value the later stages read. Imports spec and algebra."""
