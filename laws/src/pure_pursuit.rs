//! Pure pursuit as a plug-in.

use wmr_controllers::PurePursuit;

crate::law_plugin!(KinematicLaw -> KinematicController, PurePursuit, "pure_pursuit",
    "pure pursuit: w_c = v_c kappa toward a goal L ahead of the reference, v_c = v_r cos e3 + k_s e1; closed-form derivative; channel kappa",
    "pure_pursuit" => PurePursuit::default());
