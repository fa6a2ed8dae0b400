//! The backstepping law (eq 7) as a plug-in.

use wmr_controllers::Backstepping;

crate::law_plugin!(KinematicLaw -> KinematicController, Backstepping, "backstepping",
    "backstepping v_c = v_r cos e3 + k1 e1, w_c = w_r + k2 v_r e2 + k3 v_r sin e3 (eq 7); channel L1 (eq 28)",
    "backstepping" => Backstepping::PAPER);
