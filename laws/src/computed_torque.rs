//! Computed-torque control as a plug-in.

use wmr_controllers::ComputedTorque;

crate::law_plugin!(DynamicLaw -> DynamicController, ComputedTorque, "computed_torque",
    "computed torque tau = E0^-1 (nu_c' + Kp e_c + Ki int e_c), the classic baseline; channels ec1, ec2",
    "computed_torque" => ComputedTorque::default();
        tune ["kp": log(1.0, 100.0), "ki": log(0.1, 1000.0)]);
