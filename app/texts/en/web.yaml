# Texts of the web part (app/web) and of the long computations (app/jobs.py).
# Key: text; {fields} the same as in Portuguese (tests/test_texts.py checks it).

# --- Start page (app/web/routers/pages.py)
start_html_lang: en
start_tagline: An interactive laboratory for robot manipulator dynamics
start_intro: Each student moves their own arm, edits its masses and inertias and watches M(θ), C(θ, θ̇),
  G(θ), the energies and passivity update live. Works with no internet.
start_lab: Open the lab
start_docs: JSON API (OpenAPI documentation)
start_teacher: Teacher's room
start_robots: Robots of the library
start_joint: joint
start_joints: joints
start_parameters: parameters and report (JSON)
start_other_language: Português
start_none: No robot available.
start_view_planar: planar
start_view_spatial: spatial
start_kind_arm: arm
start_kind_free_body: free body

# --- Refusals of the API and the lab's relay (errors.py, security.py, app/server.py): shown in both languages
web_body_too_large: 'request body too large: this endpoint accepts at most {size}'
web_invalid_length: invalid Content-Length header
web_origin_missing: 'connection refused: the Origin header is missing'
web_origin_foreign: 'connection refused: origin {origin} is not this server''s'
web_origin_several: 'connection refused: several Origin headers'
web_too_many_new: too many new connections from this address; try again in a few seconds
web_too_many_tabs: too many open tabs from this address (at most {limit})
web_port_in_use: cannot listen on {address} ({reason}); is the port in use? try --port

# --- Long computations (app/jobs.py: BusyError, JobTimeoutError)
jobs_busy_owner: You already have a long computation running; wait for it to finish.
jobs_busy_queue: The server is busy with other long computations; try again in a few seconds.
jobs_timeout: The computation took more than {seconds} s and was stopped; ask for less at once.
jobs_failed: The computation was interrupted (its worker process stopped); try again.

# --- POST /api/inertia: what each tensor is (app/web/routers/inertia.py)
inertia_about_I_shape: about the centre of mass C, in the shape's own axes (box edges, cylinder and rod
  axis along z)
inertia_about_I_c: 'about the centre of mass C, in the axes of the link frame: I_c = R I_shape Rᵀ'
inertia_about_I_origin: about the origin O of the link frame, its axes, by the parallel-axis theorem I^O
  = I_c + m(‖r‖²𝓘 − r rᵀ), r = com from O to C (slide 9)
inertia_about_principal: principal moments (ascending) and axes (columns, in the frame's axes) of I_c
  (about_com) and of I^O (about_origin)
