"""
The rigid, non-parallel jaw of Section 3.1: one import for its design, formulas and area.

This module gathers the public names of three modules of one purpose each, so that callers need
one import:

- :mod:`~adaptive_gripper.theory.jaw_design`: the parameters :class:`RigidJawParams` and their
  YAML files (:func:`load_params`);
- :mod:`~adaptive_gripper.theory.jaw_equations`: the formulas (9)-(17), the friction bounds of
  both models (``'paper'``, ``'coulomb'``) and the prism of (III), pure numpy;
- :mod:`~adaptive_gripper.theory.jaw_area`: the adaptive factors, the adaptivity area
  (:func:`inside`, :func:`adaptivity_polygon`) and :func:`analyze`.
"""

from adaptive_gripper.theory.jaw_area import (adaptivity_polygon, analyze, inside, k_ex, k_in,
                                              radius_min, RigidJawAnalysis, top_line)
from adaptive_gripper.theory.jaw_design import (default_params_path, EXAMPLE_FILE, load_params,
                                                MAX_LENGTH, OPTIONAL_KEYS, params_from_mapping,
                                                RigidJawParams)
from adaptive_gripper.theory.jaw_equations import (a_line, alpha_bounds, alpha_cur,
                                                   alpha_cur_prism, cylinder_locking_angle,
                                                   d_min_for_length, force_components,
                                                   k_ext_psi, k_int_l, long_position_ok,
                                                   lower_bound, MODELS, moves_toward_stop,
                                                   no_self_braking, normal_force,
                                                   prism_no_upset, psi_max, radius_at_stop,
                                                   wedge_locking_angle)

__all__ = [
    'a_line', 'adaptivity_polygon', 'alpha_bounds', 'alpha_cur', 'alpha_cur_prism', 'analyze',
    'cylinder_locking_angle', 'd_min_for_length', 'default_params_path', 'EXAMPLE_FILE',
    'force_components', 'inside', 'k_ex', 'k_ext_psi', 'k_in', 'k_int_l', 'load_params',
    'long_position_ok', 'lower_bound', 'MAX_LENGTH', 'MODELS', 'moves_toward_stop',
    'no_self_braking', 'normal_force', 'OPTIONAL_KEYS', 'params_from_mapping', 'prism_no_upset',
    'psi_max', 'radius_at_stop', 'radius_min', 'RigidJawAnalysis', 'RigidJawParams', 'top_line',
    'wedge_locking_angle',
]
