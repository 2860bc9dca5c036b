# The lab's state and actions refusing input (app/lab/state.py, app/lab/actions.py): English.
engine.lab_not_numbers: "{what} must be numbers, got {got}"
engine.lab_gain: "{name} must be a finite number ≥ 0, got {got}"
engine.lab_not_finite: "{name} must be finite numbers, got {got}"
engine.lab_count: "{name} needs {count} values, got {got}"
engine.lab_frequency: "f must be ≥ 0 Hz"
engine.lab_dt_range: "Δt must be between {low} and {high} s, got {got}"
engine.lab_time_scale_range: "the time scale must be between {low} and {high}, got {got}"
engine.lab_model_error_range: "the model error must be between {low} and {high} %, got {got}"
engine.lab_choice: "{what} must be one of {choices}, got {got}"
engine.lab_unknown_robot: "unknown robot '{robot}' (one of {names})"
engine.lab_state_length: "{what} needs {n} finite numbers for {robot}, got {got}"
engine.lab_settings_joints: "the settings are for {count} joints, {robot} has {n}"
engine.lab_edits_order: "the edits must name each link 0…{last} once, in order, got {links}"
engine.lab_solid: "link {link}: unknown solid {solid}"
engine.lab_student_long: "the student identifier is longer than {count} characters"
engine.lab_state_format: "unknown tab state format {got} (this lab reads format {format})"
engine.lab_state_object: "a tab state must be a JSON object, got {got}"
engine.lab_state_needs: "a tab state needs '{key}'"
engine.lab_state_broken: "a broken tab state: {reason}"
engine.lab_state_json: "a tab state must be JSON: {reason}"
engine.lab_state_type: "{what} must be a {kind}, got {got}"
engine.lab_unknown_fields: "{what}: unknown fields {fields}"
engine.lab_no_pose: "{robot} has no pose '{pose}'"
engine.lab_link_range: "the link must be 0…{last}, got {got}"
engine.lab_sizes: "the solid '{shape}' needs {count} sizes, got {got}"
engine.lab_tensor_six: "a tensor needs 6 values (I_xx, I_yy, I_zz, I_xy, I_xz, I_yz), got {got}"
engine.lab_setup_length: "θ, θ̇ need {n} entries for {robot}"
engine.lab_no_step: "lesson {lesson} has no step '{step}'"
engine.lab_no_exercise: "lesson {lesson} has no exercise '{exercise}'"
engine.lab_not_open: "lesson {lesson} is not the open one ({open})"
engine.what.controller: the controller
engine.what.setpoint: the set point
engine.what.integrator: the integrator
engine.what.fd_method: the forward-dynamics method
engine.what.drift_correction: the drift correction
engine.what.load: the load
engine.what.c_form: the form of C
engine.what.language: the language
engine.what.shape: the shape
engine.what.feedback: the feedback
engine.what.verdict: the verdict
engine.what.settings: the settings
engine.what.panels: the panel settings
