//! Super-twisting control as a plug-in.

use wmr_controllers::SuperTwisting;

crate::law_plugin!(DynamicLaw -> DynamicController, SuperTwisting, "super_twisting",
    "super-twisting tau = E0^-1 [nu_c' + beta e_c + k1 |s|^1/2 sgn s + v], v' = k2 sgn s: continuous second-order sliding mode; channels s1, s2",
    "super_twisting" => SuperTwisting::default();
        tune ["beta": log(0.5, 50.0), "k1": log(9.0, 60.0), "k2": log(1.0, 80.0)]);
