"""Every text the lab shows, in Brazilian Portuguese and English: one table, one lookup.

Each entry of :data:`TEXT` is ``key: {"pt": ..., "en": ...}``; placeholders are
:meth:`str.format` fields and must be the same in both languages (``tests/test_lab.py``
checks it). Messages the dynamics engine raises (``InertiaError`` and its kin) are English
only; the lab shows them inside a translated sentence (``refused``, ``error``).
"""

from __future__ import annotations

import string

LANGUAGES = ("pt", "en")
"""Language codes, default first: pt = português do Brasil, en = English."""

LANGUAGE_NAMES = {"pt": "Português (Brasil)", "en": "English"}
"""Each language named in itself (the language switch shows these in every language)."""

TEXT: dict[str, dict[str, str]] = {
    "folder_lesson": {"pt": "Aula", "en": "Lesson"},
    "lesson_choose": {"pt": "Aula", "en": "Lesson"},
    "lesson_none": {"pt": "— nenhuma —", "en": "— none —"},
    "lesson_intro": {
        "pt": "Escolha uma aula: o texto aparece aqui e o laboratório se prepara para ela.",
        "en": "Pick a lesson: its text appears here and the lab gets ready for it.",
    },
    "lesson_slides": {
        "pt": "Segue os slides {first}–{last} (seção {section} do programa) · robô: {robot}",
        "en": "Follows slides {first}–{last} (syllabus section {section}) · robot: {robot}",
    },
    "lesson_open_lab": {
        "pt": "Preparar o laboratório para esta aula",
        "en": "Set the lab up for this lesson",
    },
    "lesson_symbolic": {
        "pt": "O modelo de {robot} deduzido simbolicamente (sympy, pelas equações de Lagrange)",
        "en": "The model of {robot} derived symbolically (sympy, by Lagrange's equations)",
    },
    "lesson_steps": {"pt": "Passos guiados", "en": "Guided steps"},
    "lesson_step": {"pt": "Passo {k}: preparar", "en": "Step {k}: set up"},
    "lesson_progress": {
        "pt": "Passos feitos: {done} de {total}",
        "en": "Steps done: {done} of {total}",
    },
    "lesson_exercises": {"pt": "Exercícios", "en": "Exercises"},
    "lesson_student": {
        "pt": "Sua identificação (ex.: DRE)",
        "en": "Your identifier (e.g. student number)",
    },
    "lesson_student_hint": {
        "pt": "Os números dos exercícios dependem dela: colegas recebem números diferentes, e os seus são sempre os mesmos.",
        "en": "The exercises' numbers depend on it: classmates get different numbers, and yours are always the same.",
    },
    "lesson_need_student": {
        "pt": "Digite sua identificação acima para receber os seus números.",
        "en": "Type your identifier above to get your numbers.",
    },
    "lesson_answer": {"pt": "Resposta {k} [{unit}]", "en": "Answer {k} [{unit}]"},
    "lesson_answer_hint": {
        "pt": "Um número (0,5 ou 0.5), um vetor [a, b] ou uma matriz a b; c d.",
        "en": "A number (0.5), a vector [a, b] or a matrix a b; c d.",
    },
    "lesson_check": {"pt": "Verificar {k}", "en": "Check {k}"},
    "lesson_show_solution": {"pt": "Mostrar a solução {k}", "en": "Show solution {k}"},
    "lesson_right": {"pt": "✓ Correto (tolerância {tol}).", "en": "✓ Correct (tolerance {tol})."},
    "lesson_wrong": {"pt": "✗ Ainda não. Dica: {hint}", "en": "✗ Not yet. Hint: {hint}"},
    "lesson_unreadable": {
        "pt": "Não consegui ler a resposta: {reason}",
        "en": "Could not read the answer: {reason}",
    },
    "lesson_solution": {
        "pt": "Solução: {solution} (resposta: {answer} {unit})",
        "en": "Solution: {solution} (answer: {answer} {unit})",
    },
    "lesson_setup_done": {"pt": "Laboratório preparado: {what}", "en": "Lab set up: {what}"},
    "lesson_broken": {
        "pt": "Algumas aulas não puderam ser carregadas (o arquivo e o campo estão indicados):",
        "en": "Some lessons could not be loaded (the file and field are named):",
    },
    # ---------------------------------------------------------------- header, robot, view
    "lab_title": {"pt": "Dinâmica Lab", "en": "Dinâmica Lab"},
    "intro": {
        "pt": "Mova as juntas, edite as inércias e veja M(θ), C(θ, θ̇), G(θ) e Ṁ − 2C ao vivo. "
        "Esta aba é só sua: nada do que você muda aparece para os colegas.",
        "en": "Move the joints, edit the inertias and watch M(θ), C(θ, θ̇), G(θ) and Ṁ − 2C "
        "live. This tab is yours alone: nothing you change shows in your classmates' tabs.",
    },
    "language": {"pt": "Idioma", "en": "Language"},
    "robot": {"pt": "Robô", "en": "Robot"},
    "robot_hint": {
        "pt": "Trocar de robô recomeça na pose inicial, sem as edições de inércia.",
        "en": "Switching robot starts again at the home pose, without the inertia edits.",
    },
    "folder_view": {"pt": "Cena", "en": "Scene"},
    "show_frames": {"pt": "Referenciais dos elos", "en": "Link frames"},
    "show_ee": {
        "pt": "Elipsoide de inércia do efetuador (M̄)",
        "en": "End-effector inertia ellipsoid (M̄)",
    },
    "show_ee_hint": {
        "pt": "Espaço operacional (aula 15): semi-eixos ∝ √(massa efetiva) nas direções de Λ_v⁻¹ = J_v M⁻¹ J_vᵀ, na origem do efetuador.",
        "en": "Operational space (lesson 15): semi-axes ∝ √(effective mass) along the directions of Λ_v⁻¹ = J_v M⁻¹ J_vᵀ, at the end-effector origin.",
    },
    "ee_masses": {
        "pt": "Massas efetivas no efetuador: {masses} kg · κ(J) = {cond}",
        "en": "Effective masses at the end effector: {masses} kg · κ(J) = {cond}",
    },
    "ee_singular": {
        "pt": "⚠ Perto de uma singularidade: κ(J) = {cond}; M̄ cresce sem limite numa direção.",
        "en": "⚠ Near a singularity: κ(J) = {cond}; M̄ grows without bound in one direction.",
    },
    "ee_unavailable": {
        "pt": "Só para braços não redundantes (planares, ou com 6 juntas): {reason}",
        "en": "Only for non-redundant arms (planar, or with 6 joints): {reason}",
    },
    "show_frames_hint": {
        "pt": "Referencial i de cada elo, sobre o eixo da junta i (x vermelho, y verde, z azul).",
        "en": "Frame i of each link, on joint i's axis (x red, y green, z blue).",
    },
    "show_inertia": {"pt": "CoM e elipsoides de inércia", "en": "CoM and inertia ellipsoids"},
    "show_inertia_hint": {
        "pt": "Esfera: centro de massa C_i. Elipsoide: o sólido homogêneo de mesma massa e "
        "mesmos momentos principais, alinhado com os eixos principais.",
        "en": "Sphere: centre of mass C_i. Ellipsoid: the uniform solid with the same mass and "
        "principal moments, along the principal axes.",
    },
    "view_planar": {
        "pt": "Braço planar: a câmera olha perpendicularmente ao plano do movimento.",
        "en": "Planar arm: the camera looks perpendicular to the plane of motion.",
    },
    "view_spatial": {
        "pt": "Braço espacial: arraste para girar a câmera livremente.",
        "en": "Spatial arm: drag to orbit the camera freely.",
    },
    "model_warnings": {"pt": "Avisos do modelo (em inglês)", "en": "Model warnings"},
    # ---------------------------------------------------------------- joints
    "folder_joints": {"pt": "Juntas", "en": "Joints"},
    "theta_label": {"pt": "θ{i} {joint} [{unit}]", "en": "θ{i} {joint} [{unit}]"},
    "theta_hint": {
        "pt": "Posição da junta {joint}, entre {lower} e {upper} {unit}.",
        "en": "Position of joint {joint}, between {lower} and {upper} {unit}.",
    },
    "theta_dot_label": {"pt": "θ̇{i} {joint} [{unit}/s]", "en": "θ̇{i} {joint} [{unit}/s]"},
    "theta_dot_hint": {
        "pt": "Velocidade da junta {joint}: entra em C(θ, θ̇), Ṁ e N.",
        "en": "Velocity of joint {joint}: it enters C(θ, θ̇), Ṁ and N.",
    },
    "home": {"pt": "Pose inicial", "en": "Home pose"},
    "pose": {"pt": "Pose “{name}”", "en": "Pose “{name}”"},
    "zero_velocity": {"pt": "Zerar θ̇", "en": "Zero θ̇"},
    # ---------------------------------------------------------------- matrices
    "folder_matrices": {"pt": "Matrizes ao vivo", "en": "Live matrices"},
    "c_form": {"pt": "Forma de C", "en": "Form of C"},
    "c_form_hint": {
        "pt": "As duas formas dão o mesmo C θ̇; só com Christoffel N = Ṁ − 2C é antissimétrica.",
        "en": "Both forms give the same C θ̇; only with Christoffel is N = Ṁ − 2C skew-symmetric.",
    },
    "form_slides": {"pt": "slides: M_D − ½ M_Dᵀ", "en": "slides: M_D − ½ M_Dᵀ"},
    "form_christoffel": {"pt": "Christoffel", "en": "Christoffel"},
    "state_line": {
        "pt": "No estado θ = {q}, θ̇ = {qd} (unidades SI).",
        "en": "At the state θ = {q}, θ̇ = {qd} (SI units).",
    },
    "M_title": {"pt": "Matriz de massa M(θ)", "en": "Mass matrix M(θ)"},
    "M_units": {
        "pt": "M_ij em {units}; cor: vermelho > 0, azul < 0, intensidade ∝ |M_ij| / max |M|.",
        "en": "M_ij in {units}; colour: red > 0, blue < 0, strength ∝ |M_ij| / max |M|.",
    },
    "eigenvalues": {"pt": "Autovalores de M", "en": "Eigenvalues of M"},
    "condition": {
        "pt": "Número de condição κ(M) = λ_max / λ_min",
        "en": "Condition number κ(M) = λ_max / λ_min",
    },
    "C_title": {
        "pt": "Matriz de Coriolis e centrífuga C(θ, θ̇)",
        "en": "Coriolis and centrifugal matrix C(θ, θ̇)",
    },
    "C_units": {
        "pt": "C_ij em {units} (forma: {form}); C θ̇ em {torque}.",
        "en": "C_ij in {units} (form: {form}); C θ̇ in {torque}.",
    },
    "G_title": {"pt": "Vetor de gravidade G(θ)", "en": "Gravity vector G(θ)"},
    "G_units": {"pt": "G_i em {torque}.", "en": "G_i in {torque}."},
    "N_title": {"pt": "N = Ṁ − 2C", "en": "N = Ṁ − 2C"},
    "N_units": {
        "pt": "N_ij em {units}. ‖N + Nᵀ‖ = {skew} (zero quando N é antissimétrica); "
        "θ̇ᵀ N θ̇ = {power} W (sempre zero).",
        "en": "N_ij in {units}. ‖N + Nᵀ‖ = {skew} (zero when N is skew-symmetric); "
        "θ̇ᵀ N θ̇ = {power} W (always zero).",
    },
    "units_M_revolute": {"pt": "kg·m²", "en": "kg·m²"},
    "units_M_mixed": {
        "pt": "kg·m² (rotativa–rotativa), kg·m (rotativa–prismática), kg (prismática–prismática)",
        "en": "kg·m² (revolute–revolute), kg·m (revolute–prismatic), kg (prismatic–prismatic)",
    },
    "units_C_revolute": {"pt": "kg·m²/s = N·m·s", "en": "kg·m²/s = N·m·s"},
    "units_C_mixed": {
        "pt": "unidades de M por segundo",
        "en": "the units of M per second",
    },
    "units_torque_revolute": {"pt": "N·m", "en": "N·m"},
    "units_torque_mixed": {
        "pt": "N·m (juntas rotativas) ou N (prismáticas)",
        "en": "N·m (revolute joints) or N (prismatic)",
    },
    "singular": {"pt": "M singular", "en": "M singular"},
    # ---------------------------------------------------------------- inertia editor
    "folder_inertia": {"pt": "Editor de inércia", "en": "Inertia editor"},
    "link": {"pt": "Elo", "en": "Link"},
    "mass": {"pt": "Massa m [kg]", "en": "Mass m [kg]"},
    "com": {"pt": "r_c [m]", "en": "r_c [m]"},
    "com_hint": {
        "pt": "Centro de massa: de O_i até C_i, nos eixos do referencial i.",
        "en": "Centre of mass: from O_i to C_i, in the axes of frame i.",
    },
    "shape": {"pt": "I_c a partir de", "en": "I_c from"},
    "shape_hint": {
        "pt": "Sólidos homogêneos em torno de C_i, arestas/eixo ao longo dos eixos do referencial i.",
        "en": "Uniform solids about C_i, edges/axis along the axes of frame i.",
    },
    "shape_keep": {"pt": "manter o tensor atual", "en": "keep the current tensor"},
    "shape_box": {"pt": "caixa l × w × h", "en": "box l × w × h"},
    "shape_cylinder": {"pt": "cilindro r × h (eixo z)", "en": "cylinder r × h (z axis)"},
    "shape_sphere": {"pt": "esfera de raio r", "en": "sphere of radius r"},
    "shape_rod": {
        "pt": "barra fina de comprimento l (eixo z)",
        "en": "thin rod of length l (z axis)",
    },
    "shape_tensor": {"pt": "tensor digitado", "en": "typed tensor"},
    "rod_length": {"pt": "Comprimento l [m]", "en": "Length l [m]"},
    "shape_rpy": {
        "pt": "Orientação (roll, pitch, yaw) [°]",
        "en": "Orientation (roll, pitch, yaw) [°]",
    },
    "shape_rpy_hint": {
        "pt": "Eixos do sólido em relação aos do referencial i: R = Rz(yaw) Ry(pitch) Rx(roll); I_c = R I_sólido Rᵀ. O sólido é desenhado, translúcido, centrado em C_i.",
        "en": "The solid's axes relative to frame i's: R = Rz(yaw) Ry(pitch) Rx(roll); I_c = R I_solid Rᵀ. The solid is drawn, translucent, centred at C_i.",
    },
    "box_size": {"pt": "l × w × h [m]", "en": "l × w × h [m]"},
    "box_size_hint": {
        "pt": "Arestas ao longo de x, y, z do referencial i.",
        "en": "Edges along x, y, z of frame i.",
    },
    "radius": {"pt": "Raio r [m]", "en": "Radius r [m]"},
    "height": {"pt": "Altura h [m]", "en": "Height h [m]"},
    "tensor_diag": {"pt": "Ixx, Iyy, Izz [kg·m²]", "en": "Ixx, Iyy, Izz [kg·m²]"},
    "tensor_products": {"pt": "Ixy, Ixz, Iyz [kg·m²]", "en": "Ixy, Ixz, Iyz [kg·m²]"},
    "tensor_hint": {
        "pt": "I_c em torno de C_i, eixos do referencial i (produtos com o sinal do URDF).",
        "en": "I_c about C_i, axes of frame i (products with URDF's sign).",
    },
    "apply": {"pt": "Aplicar", "en": "Apply"},
    "reset_link": {"pt": "Restaurar este elo", "en": "Reset this link"},
    "reset_all": {"pt": "Restaurar todos os elos", "en": "Reset all links"},
    "edit_ok": {
        "pt": "Elo {link} atualizado: M, C, G, N e a cena já usam os novos valores (só nesta aba).",
        "en": "Link {link} updated: M, C, G, N and the scene now use the new values (this tab only).",
    },
    "reset_link_ok": {
        "pt": "Elo {link} restaurado aos valores do arquivo do robô.",
        "en": "Link {link} reset to the robot file's values.",
    },
    "reset_all_ok": {
        "pt": "Todos os elos restaurados aos valores do arquivo do robô.",
        "en": "All links reset to the robot file's values.",
    },
    "refused": {
        "pt": "**Recusado** — o valor anterior foi mantido. Motivo (do motor de dinâmica): {reason}",
        "en": "**Refused** — the previous value is kept. Reason (from the dynamics engine): {reason}",
    },
    "info_title": {"pt": "Elo {link} agora", "en": "Link {link} now"},
    "info_mass": {"pt": "m = {mass} kg", "en": "m = {mass} kg"},
    "info_com": {
        "pt": "r_c = {com} m (de O_i até C_i, eixos do referencial i)",
        "en": "r_c = {com} m (from O_i to C_i, axes of frame i)",
    },
    "info_Ic": {
        "pt": "I_c em torno de C_i, eixos do referencial i [kg·m²]",
        "en": "I_c about C_i, axes of frame i [kg·m²]",
    },
    "info_Ii": {
        "pt": "I^i em torno de O_i, eixos do referencial i [kg·m²]: I^i = I_c + m(‖r_c‖² 𝓘 − r_c r_cᵀ)",
        "en": "I^i about O_i, axes of frame i [kg·m²]: I^i = I_c + m(‖r_c‖² 𝓘 − r_c r_cᵀ)",
    },
    "info_principal": {
        "pt": "Momentos principais de I_c: {moments} kg·m²; eixos principais (colunas, eixos do referencial i):",
        "en": "Principal moments of I_c: {moments} kg·m²; principal axes (columns, axes of frame i):",
    },
    "info_triangle": {
        "pt": "Atenção: estes momentos violam a desigualdade triangular (I1 + I2 < I3): nenhum corpo real os tem.",
        "en": "Note: these moments violate the triangle inequality (I1 + I2 < I3): no real body has them.",
    },
    # ---------------------------------------------------------------- simulation
    "folder_sim": {"pt": "Simulação", "en": "Simulation"},
    "play": {"pt": "▶ Iniciar", "en": "▶ Play"},
    "pause": {"pt": "‖ Pausar", "en": "‖ Pause"},
    "step": {"pt": "▶| Um passo Δt", "en": "▶| One step Δt"},
    "reset_sim": {"pt": "⟲ Voltar ao início", "en": "⟲ Reset"},
    "sim_help": {
        "pt": "Durante a simulação os sliders seguem θ. Arrastar um slider **segura** aquela "
        "junta: θᵢ vai para o valor do slider, θ̇ᵢ = 0, e a simulação continua dali; um θ̇ "
        "digitado dá um empurrão. Controlador, física e inércias valem na hora. "
        "“Voltar ao início” devolve a pose em que a simulação começou (t = 0); mudar a pose "
        "com a simulação pausada começa uma nova.",
        "en": "While the simulation runs, the sliders follow θ. Dragging a slider **holds** that "
        "joint: θᵢ jumps to the slider, θ̇ᵢ = 0, and the simulation goes on from there; a typed "
        "θ̇ gives a push. Controller, physics and inertias apply at once. “Reset” returns to "
        "the pose the simulation started from (t = 0); changing the pose while paused starts "
        "a new run.",
    },
    "sim_running": {"pt": "▶ rodando · t = {t} s", "en": "▶ running · t = {t} s"},
    "sim_paused": {"pt": "‖ pausada · t = {t} s", "en": "‖ paused · t = {t} s"},
    "lab_waiting": {
        "pt": "Preparando o seu laboratório… (a turma está chegando: {position}º na fila)",
        "en": "Preparing your lab… (the class is arriving: number {position} in line)",
    },
    "sim_slow": {
        "pt": "⏱ tempo real ×{factor} — passo menor que o laboratório consegue: Δt = {dt} s pede mais contas do que a sua parte do motor permite, então a sua simulação anda mais devagar que o relógio (só a sua). Aumente Δt ou diminua a escala de tempo.",
        "en": "⏱ real time ×{factor} — a smaller step than the lab can keep up with: Δt = {dt} s asks for more work than your share of the engine allows, so your simulation runs slower than the clock (only yours). Increase Δt or lower the time scale.",
    },
    "sim_stopped": {
        "pt": "‖ parada · pressione Iniciar ou Um passo",
        "en": "‖ stopped · press Play or One step",
    },
    "beyond_limits": {
        "pt": "⚠ {joints} além dos limites da junta: o controle deslizante mostra o limite; a simulação não impõe limites (as equações do curso não têm batentes).",
        "en": "⚠ {joints} beyond the joint limits: the slider shows the limit; the simulation does not enforce limits (the course's equations have no joint stops).",
    },
    "sim_message": {
        "pt": "**Simulação pausada** — {message}",
        "en": "**Simulation paused** — {message}",
    },
    "time_scale": {"pt": "Escala de tempo", "en": "Time scale"},
    "time_scale_hint": {
        "pt": "Segundos simulados por segundo real (1 = tempo real).",
        "en": "Simulated seconds per wall-clock second (1 = real time).",
    },
    "integrator": {"pt": "Integrador", "en": "Integrator"},
    "integrator_semi_implicit_euler": {
        "pt": "Euler semi-implícito (1ª ordem, simplético)",
        "en": "semi-implicit Euler (1st order, symplectic)",
    },
    "integrator_rk4": {"pt": "Runge–Kutta 4 (4ª ordem)", "en": "Runge–Kutta 4 (4th order)"},
    "dt": {"pt": "Passo Δt [s]", "en": "Step Δt [s]"},
    "dt_hint": {
        "pt": "Passo de integração, de 0,0001 a 0,05 s.",
        "en": "Integration step, from 0.0001 to 0.05 s.",
    },
    "fd_method": {"pt": "Dinâmica direta θ̈ =", "en": "Forward dynamics θ̈ ="},
    "fd_aba": {"pt": "ABA (corpos articulados, O(n))", "en": "ABA (articulated bodies, O(n))"},
    "fd_mass_matrix": {
        "pt": "M⁻¹(τ − Cθ̇ − Fθ̇ − G) (matriz de massa)",
        "en": "M⁻¹(τ − Cθ̇ − Fθ̇ − G) (mass matrix)",
    },
    "controller": {"pt": "Controlador", "en": "Controller"},
    "controller_none": {"pt": "nenhum: τ = 0", "en": "none: τ = 0"},
    "controller_damping": {"pt": "amortecimento: τ = −K_d θ̇", "en": "damping: τ = −K_d θ̇"},
    "controller_pd_gravity": {
        "pt": "PD + gravidade: τ = K_p e − K_d θ̇ + Ĝ(θ)",
        "en": "PD + gravity: τ = K_p e − K_d θ̇ + Ĝ(θ)",
    },
    "controller_computed_torque": {
        "pt": "torque calculado: seguir uma senoide",
        "en": "computed torque: track a sinusoid",
    },
    "controller_manual": {"pt": "torque manual (sliders)", "en": "manual torque (sliders)"},
    "controller_hint": {
        "pt": "e = θ_d − θ. Ĝ e o modelo do torque calculado são os do controlador (veja o erro de modelo).",
        "en": "e = θ_d − θ. Ĝ and the computed torque's model are the controller's (see the model error).",
    },
    "K_d_damping": {"pt": "K_d [N·m·s/rad]", "en": "K_d [N·m·s/rad]"},
    "K_p_pd": {"pt": "K_p [N·m/rad]", "en": "K_p [N·m/rad]"},
    "K_d_pd": {"pt": "K_d [N·m·s/rad]", "en": "K_d [N·m·s/rad]"},
    "K_p_ct": {"pt": "K_p [1/s²]", "en": "K_p [1/s²]"},
    "K_d_ct": {"pt": "K_d [1/s]", "en": "K_d [1/s]"},
    "gains_ct_hint": {
        "pt": "τ = M̂(θ)(θ̈_d + K_d ė + K_p e) + Ĉθ̇ + F̂θ̇ + Ĝ: com o modelo certo, ë + K_d ė + K_p e = 0.",
        "en": "τ = M̂(θ)(θ̈_d + K_d ė + K_p e) + Ĉθ̇ + F̂θ̇ + Ĝ: with the right model, ë + K_d ė + K_p e = 0.",
    },
    "setpoint": {"pt": "Referência θ_d", "en": "Set point θ_d"},
    "setpoint_start": {
        "pt": "a pose do início (os sliders ao dar Iniciar)",
        "en": "the start pose (the sliders when Play was pressed)",
    },
    "setpoint_home": {"pt": "a pose inicial do robô (home)", "en": "the robot's home pose"},
    "amplitude": {"pt": "Amplitude A [rad ou m]", "en": "Amplitude A [rad or m]"},
    "frequency": {"pt": "Frequência f [Hz]", "en": "Frequency f [Hz]"},
    "trajectory_hint": {
        "pt": "θ_d(t) = θ_início + A sen(2π f t), em todas as juntas.",
        "en": "θ_d(t) = θ_start + A sin(2π f t), on every joint.",
    },
    "per_joint": {"pt": "A e f por junta", "en": "A and f per joint"},
    "amplitude_i": {"pt": "A{i} {joint} [{unit}]", "en": "A{i} {joint} [{unit}]"},
    "frequency_i": {"pt": "f{i} {joint} [Hz]", "en": "f{i} {joint} [Hz]"},
    "model_error": {
        "pt": "Erro de modelo: massa do último elo [%]",
        "en": "Model error: mass of the last link [%]",
    },
    "model_error_hint": {
        "pt": "O controlador usa m̂ = m (1 + x/100) para o elo {link}; o robô simulado não muda.",
        "en": "The controller uses m̂ = m (1 + x/100) for link {link}; the simulated robot does not change.",
    },
    "tau_i": {"pt": "τ{i} {joint} [{unit}]", "en": "τ{i} {joint} [{unit}]"},
    "folder_physics": {"pt": "Física", "en": "Physics"},
    "gravity": {"pt": "Gravidade g", "en": "Gravity g"},
    "friction": {"pt": "Atrito viscoso F θ̇ (do robô)", "en": "Viscous friction F θ̇ (the robot's)"},
    "rotor": {
        "pt": "Inércia do rotor I_m N² (do robô)",
        "en": "Rotor inertia I_m N² (the robot's)",
    },
    "physics_hint": {
        "pt": "Desligado: g = 0, F = 0 ou I_m = 0 neste braço (painéis e simulação).",
        "en": "Off: g = 0, F = 0 or I_m = 0 for this arm (panels and simulation).",
    },
    "force_on": {"pt": "Força no efetuador f_ext", "en": "End-effector force f_ext"},
    "force": {"pt": "f_ext [N] (eixos do mundo)", "en": "f_ext [N] (world axes)"},
    "force_hint": {
        "pt": "A força que o efetuador exerce sobre o ambiente (a seta): τ = Mθ̈ + Cθ̇ + Fθ̇ + G + Jᵀf_ext; "
        "o ambiente empurra o braço com −f_ext.",
        "en": "The force the end effector exerts on its environment (the arrow): τ = Mθ̈ + Cθ̇ + Fθ̇ + G + Jᵀf_ext; "
        "the environment pushes the arm with −f_ext.",
    },
    # ---------------------------------------------------------------- torque split
    "split_title": {"pt": "Decomposição do torque", "en": "Torque split"},
    "split_tau": {"pt": "τ (controlador)", "en": "τ (controller)"},
    "split_ext": {"pt": "−Jᵀf_ext", "en": "−Jᵀf_ext"},
    "split_Mqdd": {"pt": "M θ̈", "en": "M θ̈"},
    "split_Cqd": {"pt": "C θ̇", "en": "C θ̇"},
    "split_G": {"pt": "G", "en": "G"},
    "split_Fqd": {"pt": "F θ̇", "en": "F θ̇"},
    "split_note": {
        "pt": "Em {torque}: τ − Jᵀf_ext = Mθ̈ + Cθ̇ + G + Fθ̇, θ̈ pela ABA (resíduo {residual}).",
        "en": "In {torque}: τ − Jᵀf_ext = Mθ̈ + Cθ̇ + G + Fθ̇, θ̈ by the ABA (residual {residual}).",
    },
    "split_waiting": {
        "pt": "A decomposição do torque aparece na próxima atualização da simulação.",
        "en": "The torque split shows at the simulation's next update.",
    },
    # ---------------------------------------------------------------- plots
    "folder_plots": {"pt": "Gráficos ao vivo", "en": "Live plots"},
    "plots_intro": {
        "pt": "Eixo x: tempo simulado t [s], janela dos últimos {window} s.",
        "en": "x axis: simulated time t [s], a window of the last {window} s.",
    },
    "plot_theta": {"pt": "Posições θ(t)", "en": "Positions θ(t)"},
    "plot_energy": {"pt": "Energia [J]", "en": "Energy [J]"},
    "plot_power": {"pt": "Potência [W]", "en": "Power [W]"},
    "plot_passivity": {"pt": "Passividade de N = Ṁ − 2C [W]", "en": "Passivity of N = Ṁ − 2C [W]"},
    "series_theta": {"pt": "θ{i}", "en": "θ{i}"},
    "series_theta_ref": {"pt": "θd{i}", "en": "θd{i}"},
    "series_K": {"pt": "K (cinética)", "en": "K (kinetic)"},
    "series_P": {"pt": "P (potencial)", "en": "P (potential)"},
    "series_E": {"pt": "E = K + P", "en": "E = K + P"},
    "series_power": {"pt": "θ̇ᵀτ injetada", "en": "θ̇ᵀτ injected"},
    "series_power_friction": {"pt": "θ̇ᵀτ − θ̇ᵀFθ̇", "en": "θ̇ᵀτ − θ̇ᵀFθ̇"},
    "series_dEdt": {"pt": "dE/dt (diferença finita)", "en": "dE/dt (finite difference)"},
    "series_qdNqd": {"pt": "θ̇ᵀNθ̇", "en": "θ̇ᵀNθ̇"},
    "series_xNx": {"pt": "xᵀNx (x fixo, aleatório)", "en": "xᵀNx (x fixed, random)"},
    "drift": {
        "pt": "Deriva de E: E(t) − E({t0} s) = {drift} J; máx |ΔE| = {max} J.",
        "en": "Drift of E: E(t) − E({t0} s) = {drift} J; max |ΔE| = {max} J.",
    },
    "drift_none": {"pt": "Deriva de E: —", "en": "Drift of E: —"},
    "energy_note": {
        "pt": "Com τ = 0 e sem atrito, E deve ficar constante (a deriva mede o erro do integrador); "
        "com τ = −K_d θ̇, E só pode diminuir. A deriva conta desde a última mudança sua.",
        "en": "With τ = 0 and no friction E must stay flat (its drift is the integrator's error); "
        "with τ = −K_d θ̇ it can only decrease. The drift counts from your last change.",
    },
    "power_note": {
        "pt": "dE/dt entre duas atualizações deve igualar θ̇ᵀτ − θ̇ᵀFθ̇ (com f_ext, τ inclui −Jᵀf_ext).",
        "en": "dE/dt between two updates must equal θ̇ᵀτ − θ̇ᵀFθ̇ (with f_ext, τ includes −Jᵀf_ext).",
    },
    "passivity_note": {
        "pt": "C na forma {form}: θ̇ᵀNθ̇ = 0 sempre; xᵀNx = 0 para todo x só com Christoffel.",
        "en": "C in the form {form}: θ̇ᵀNθ̇ = 0 always; xᵀNx = 0 for every x only with Christoffel.",
    },
    "plot_tracking": {
        "pt": "Erro de rastreamento θd − θ por junta [rad, m]",
        "en": "Tracking error θd − θ per joint [rad, m]",
    },
    "series_tracking": {"pt": "e{i} = θd{i} − θ{i}", "en": "e{i} = θd{i} − θ{i}"},
    "tracking_note": {
        "pt": "Só com um controlador que segue uma referência (PD + gravidade, torque calculado). "
        "Com o modelo certo o torque calculado dá θ̈ = v e o erro fica no nível do integrador; "
        "com erro de modelo, não.",
        "en": "Only with a controller that follows a reference (PD + gravity, computed torque). "
        "With the right model computed torque gives θ̈ = v and the error stays at the "
        "integrator's level; with a model error, it does not.",
    },
    "plot_constraint": {
        "pt": "Esforço de vínculo f_T (braço sobre a carga) [N, N·m]",
        "en": "Constraint wrench f_T (arm on the load) [N, N·m]",
    },
    "series_fT_x": {"pt": "f_Tx [N]", "en": "f_Tx [N]"},
    "series_fT_y": {"pt": "f_Ty [N]", "en": "f_Ty [N]"},
    "series_tau_T": {"pt": "τ_T [N·m]", "en": "τ_T [N·m]"},
    "constraint_note": {
        "pt": "f_T dos sistemas dos slides 72–73 (f_T = −λ, λ o esforço do carro sobre o braço). "
        "Carga no braço: Aᵀf_T = 0, f_Tx = 0; carga separada: f_Tx = m_c ẍ_T.",
        "en": "f_T from the systems of slides 72–73 (f_T = −λ, λ the carriage's wrench on the arm). "
        "Load in the arm: Aᵀf_T = 0, f_Tx = 0; separate load: f_Tx = m_c ẍ_T.",
    },
    "plot_phi": {
        "pt": "Deriva do vínculo máx |φ| [m, rad] (escala log)",
        "en": "Constraint drift max |φ| [m, rad] (log scale)",
    },
    "series_phi": {"pt": "máx |φ|", "en": "max |φ|"},
    "phi_note": {
        "pt": "φ = (x_T − x_c, y_T, θ_T). Sem correção o integrador deixa φ crescer; Baumgarte "
        "(α = β = 10 s⁻¹) puxa φ de volta, a projeção o leva a 0 ao fim de cada atualização (1/30 s).",
        "en": "φ = (x_T − x_c, y_T, θ_T). With no correction the integrator lets φ grow; "
        "Baumgarte (α = β = 10 s⁻¹) pulls φ back, the projection puts it at 0 at the end of every "
        "update (1/30 s).",
    },
    "drift_correction": {
        "pt": "Correção da deriva do vínculo",
        "en": "Constraint drift correction",
    },
    "drift_correction_hint": {
        "pt": "Como a simulação mantém φ(θ) = 0 (cadeia fechada, aula 16).",
        "en": "How the simulation keeps φ(θ) = 0 (closed chain, lesson 16).",
    },
    "drift_correction_both": {"pt": "Baumgarte + projeção", "en": "Baumgarte + projection"},
    "drift_correction_baumgarte": {
        "pt": "Baumgarte (α = β = 10 s⁻¹)",
        "en": "Baumgarte (α = β = 10 s⁻¹)",
    },
    "drift_correction_projection": {"pt": "Projeção em φ = 0", "en": "Projection onto φ = 0"},
    "drift_correction_none": {"pt": "Nenhuma", "en": "None"},
    "load": {"pt": "Carga (carro) em f_T", "en": "Load (carriage) in f_T"},
    "load_hint": {
        "pt": "Só muda como f_T é contado (slides 72–73); o movimento é o mesmo.",
        "en": "Only changes how f_T is counted (slides 72–73); the motion is the same.",
    },
    "load_separate": {"pt": "Corpo separado m_c", "en": "Separate body m_c"},
    "load_arm": {"pt": "Parte do braço", "en": "Part of the arm"},
    # ---------------------------------------------------------------- recursion tab
    "folder_recursion": {"pt": "Recursão", "en": "Recursion"},
    "rnea_folder": {
        "pt": "Newton–Euler recursivo, passo a passo",
        "en": "Recursive Newton–Euler, step by step",
    },
    "rnea_intro": {
        "pt": "Congela o estado atual (θ, θ̇ e θ̈ = ABA com o τ da simulação, 0 sem controlador) e "
        "percorre a varredura para frente (elo 1 … n: V_i, α_i) e a para trás (elo n … 1: f_i, τ_i). "
        "Setas no ponto O_i — para frente: v azul, ω roxa, v̇ verde, ω̇ laranja; para trás: F "
        "vermelha, T marrom —, cada uma em escala com a maior do seu tipo ao longo da cadeia.",
        "en": "Freezes the current state (θ, θ̇ and θ̈ = ABA with the simulation's τ, 0 with no "
        "controller) and walks the forward sweep (link 1 … n: V_i, α_i) and the backward sweep "
        "(link n … 1: f_i, τ_i). Arrows at the point O_i — forward: v blue, ω purple, v̇ green, "
        "ω̇ orange; backward: F red, T brown — each scaled against the largest of its kind along "
        "the chain.",
    },
    "rnea_prev": {"pt": "◀ Passo anterior", "en": "◀ Previous step"},
    "rnea_next": {"pt": "Próximo passo ▶", "en": "Next step ▶"},
    "rnea_restart": {"pt": "Recomeçar no estado atual", "en": "Restart at the current state"},
    "rnea_waiting": {
        "pt": "Clique em “Próximo passo ▶” para começar no estado atual.",
        "en": "Click “Next step ▶” to start at the current state.",
    },
    "rnea_where_forward": {
        "pt": "**Varredura para frente, elo {i} de {n}** (passo {k} de {total})",
        "en": "**Forward sweep, link {i} of {n}** (step {k} of {total})",
    },
    "rnea_where_backward": {
        "pt": "**Varredura para trás, elo {i} de {n}** (passo {k} de {total})",
        "en": "**Backward sweep, link {i} of {n}** (step {k} of {total})",
    },
    "rnea_state": {
        "pt": "Estado congelado: θ = {q}, θ̇ = {qd}, θ̈ = {qdd}",
        "en": "Frozen state: θ = {q}, θ̇ = {qd}, θ̈ = {qdd}",
    },
    "rnea_axes": {
        "pt": "Eixos do mundo, no ponto O_i (origem do sistema do elo i); f_i é o esforço que o elo "
        "i − 1 aplica no elo i pela junta i.",
        "en": "World axes, at the point O_i (origin of link i's frame); f_i is the wrench link "
        "i − 1 applies on link i through joint i.",
    },
    "rnea_forward": {
        "pt": "Para frente (i = 1 … n)",
        "en": "Forward (i = 1 … n)",
    },
    "rnea_backward": {
        "pt": "Para trás (i = n … 1), f_{n+1} = f_ext",
        "en": "Backward (i = n … 1), f_{n+1} = f_ext",
    },
    "rnea_gravity_note": {
        "pt": "Gravidade: α₀ = [−g; 0] (a base acelerando para cima); os slides escrevem [g; 0], "
        "com o sinal trocado.",
        "en": "Gravity: α₀ = [−g; 0] (the base accelerating upwards); the slides write [g; 0], "
        "with the wrong sign.",
    },
    "analysis_live": {
        "pt": "Atualizar os painéis abaixo durante a simulação (1 vez por segundo)",
        "en": "Update the panels below while simulating (once a second)",
    },
    "analysis_live_hint": {
        "pt": "Parado, eles sempre acompanham o estado; rodando, só com esta opção (custam CPU do servidor).",
        "en": "At rest they always follow the state; while running, only with this option (they cost server CPU).",
    },
    "closed_folder": {"pt": "Cadeia fechada (trilho)", "en": "Closed chain (rail)"},
    "closed_intro": {
        "pt": "φ: quanto o laço está aberto; φ̇ = Aθ̇; λ: esforço do carro sobre o braço (árvore, "
        "[[M, Aᵀ], [A, 0]]); f_T: esforço do braço sobre a carga pelos sistemas dos slides 72–73 "
        "(com carga separada f_T = −λ).",
        "en": "φ: how far the loop is open; φ̇ = Aθ̇; λ: the carriage's wrench on the arm (tree, "
        "[[M, Aᵀ], [A, 0]]); f_T: the arm's wrench on the load by the systems of slides 72–73 "
        "(with a separate load f_T = −λ).",
    },
    "closed_head": {
        "pt": "<tr><th>vínculo</th><th>φ</th><th>φ̇</th><th></th><th>λ</th><th>f_T</th></tr>",
        "en": "<tr><th>constraint</th><th>φ</th><th>φ̇</th><th></th><th>λ</th><th>f_T</th></tr>",
    },
    "closed_settings": {
        "pt": "Correção: {correction}; carga: {load} (pasta Física).",
        "en": "Correction: {correction}; load: {load} (Physics folder).",
    },
    "ee_not_square": {
        "pt": "Elipsoide indisponível: a tarefa do efetuador tem {m} coordenadas e o robô {n} juntas; "
        "J precisa ser quadrada (braço não redundante: planar 3R ou 6 juntas).",
        "en": "Ellipsoid unavailable: the end-effector task has {m} coordinates and the robot {n} "
        "joints; J must be square (a non-redundant arm: planar 3R or 6 joints).",
    },
    "uses_folder": {"pt": "Usos da recursão (slide 61)", "en": "Uses of the recursion (slide 61)"},
    "uses_intro": {
        "pt": "O Newton–Euler com as entradas do slide 61, ao lado do cálculo direto, no estado "
        "atual: G com θ̇ = θ̈ = 0; Jᵀv com f_ext = v e α₀ = θ̇ = θ̈ = 0; J q e J̇ q pela varredura "
        "para frente com θ̇ = q (aqui q = o θ̇ atual do braço) e α₀ = θ̈ = 0.",
        "en": "Newton–Euler with slide 61's inputs, beside the direct computation, at the current "
        "state: G with θ̇ = θ̈ = 0; Jᵀv with f_ext = v and α₀ = θ̇ = θ̈ = 0; J q and J̇ q from the "
        "forward sweep with θ̇ = q (here q = the arm's current θ̇) and α₀ = θ̈ = 0.",
    },
    "uses_bad_wrench": {
        "pt": "o esforço v precisa de números finitos (N, N·m)",
        "en": "the wrench v needs finite numbers (N, N·m)",
    },
    "uses_force": {"pt": "v: força F [N]", "en": "v: force F [N]"},
    "uses_moment": {"pt": "v: momento T [N·m]", "en": "v: moment T [N·m]"},
    "uses_head": {
        "pt": "<tr><th></th><th>pela recursão</th><th>direto</th><th>máx |dif.|</th></tr>",
        "en": "<tr><th></th><th>by the recursion</th><th>direct</th><th>max |diff.|</th></tr>",
    },
    "uses_G": {"pt": "G(θ) (Lagrange)", "en": "G(θ) (Lagrange)"},
    "uses_JT_v": {"pt": "Jᵀv (J geométrico)", "en": "Jᵀv (geometric J)"},
    "uses_J_x": {"pt": "J θ̇ = [v; ω]", "en": "J θ̇ = [v; ω]"},
    "uses_Jdot_x": {"pt": "J̇ θ̇ = [v̇; ω̇]", "en": "J̇ θ̇ = [v̇; ω̇]"},
    "uses_units": {
        "pt": "G, Jᵀv em N·m (N nas prismáticas); J θ̇ em m/s e rad/s; J̇ θ̇ em m/s² e rad/s²; "
        "eixos do mundo, na origem do efetuador.",
        "en": "G, Jᵀv in N·m (N for prismatic joints); J θ̇ in m/s and rad/s; J̇ θ̇ in m/s² and "
        "rad/s²; world axes, at the end-effector origin.",
    },
    # ---------------------------------------------------------------- Recursion tab: cost, ABA,
    # spatial operators, operational space (app/lab/analysis.py)
    # ------------------------------------------------------------------ cost
    "folder_cost": {"pt": "Custo", "en": "Cost"},
    "cost_intro": {
        "pt": "Aulas 11 e 14: operações contadas numa execução instrumentada (cadeias seriais "
        "rotacionais aleatórias) e tempo medido por chamada do motor.",
        "en": "Lessons 11 and 14: operations counted by an instrumented run (random revolute "
        "serial chains) and measured time per engine call.",
    },
    "cost_button": {"pt": "Contar operações n = 1…12", "en": "Count operations n = 1…12"},
    "cost_hint": {
        "pt": "Leva cerca de 1 s; roda em segundo plano.",
        "en": "Takes about 1 s; runs in the background.",
    },
    "cost_idle": {
        "pt": "Aperte o botão para contar.",
        "en": "Press the button to count.",
    },
    "cost_running": {"pt": "Contando… {percent} %", "en": "Counting… {percent} %"},
    "cost_done": {
        "pt": "Pronto: n = 1…12 em {seconds} s.",
        "en": "Done: n = 1…12 in {seconds} s.",
    },
    "cost_failed": {"pt": "A contagem falhou: {reason}", "en": "The count failed: {reason}"},
    "plot_mul": {
        "pt": "Multiplicações por chamada × n",
        "en": "Multiplications per call × n",
    },
    "plot_time": {"pt": "Tempo por chamada [µs] × n", "en": "Time per call [µs] × n"},
    "series_rnea_mul": {"pt": "NE recursivo (contado)", "en": "Recursive NE (counted)"},
    "series_lagrange_mul": {"pt": "Lagrange (contado)", "en": "Lagrange (counted)"},
    "series_slide_ne": {"pt": "slide 56: 150n − 48", "en": "slide 56: 150n − 48"},
    "series_slide_lagrange": {
        "pt": "slide 56: Lagrange 66.271 (n = 6)",
        "en": "slide 56: Lagrangian 66,271 (n = 6)",
    },
    "series_t_rnea": {"pt": "RNEA τ [µs]", "en": "RNEA τ [µs]"},
    "series_t_lagrange": {"pt": "Lagrange M, C, G [µs]", "en": "Lagrange M, C, G [µs]"},
    "series_t_aba": {"pt": "ABA θ̈ [µs]", "en": "ABA θ̈ [µs]"},
    "series_t_mm": {"pt": "M⁻¹(τ − …) θ̈ [µs]", "en": "M⁻¹(τ − …) θ̈ [µs]"},
    "cost_table_title": {
        "pt": "n = 6: contado aqui × slide 56",
        "en": "n = 6: counted here × slide 56",
    },
    "cost_col_here": {"pt": "aqui", "en": "here"},
    "cost_col_slide": {"pt": "slide 56", "en": "slide 56"},
    "cost_row_rnea_mul": {"pt": "NE recursivo, mult.", "en": "Recursive NE, mul."},
    "cost_row_rnea_add": {"pt": "NE recursivo, adições", "en": "Recursive NE, add."},
    "cost_row_lagrange_mul": {"pt": "Lagrange, mult.", "en": "Lagrange, mul."},
    "cost_row_lagrange_add": {"pt": "Lagrange, adições", "en": "Lagrange, add."},
    "cost_fit_linear": {
        "pt": "{what}: primeiras diferenças constantes ⇒ exatamente {a}n {sign} {b}",
        "en": "{what}: constant first differences ⇒ exactly {a}n {sign} {b}",
    },
    "cost_fit_quartic": {
        "pt": "{what}: quartas diferenças constantes = {d} ⇒ termo líder {lead} n⁴",
        "en": "{what}: constant fourth differences = {d} ⇒ leading term {lead} n⁴",
    },
    "cost_fit_none": {
        "pt": "{what}: as diferenças não são constantes (nenhum polinômio de grau ≤ 4 exato)",
        "en": "{what}: the differences are not constant (no exact polynomial of degree ≤ 4)",
    },
    "what_rnea_mul": {"pt": "NE recursivo, multiplicações", "en": "Recursive NE, multiplications"},
    "what_rnea_add": {"pt": "NE recursivo, adições", "en": "Recursive NE, additions"},
    "what_lagrange_mul": {"pt": "Lagrange, multiplicações", "en": "Lagrange, multiplications"},
    "what_lagrange_add": {"pt": "Lagrange, adições", "en": "Lagrange, additions"},
    "cost_time_n6": {
        "pt": "Tempo medido em n = 6 (melhor de 5): RNEA {rnea} µs, Lagrange {lagrange} µs, "
        "ABA {aba} µs, M⁻¹ {mm} µs.",
        "en": "Measured time at n = 6 (best of 5): RNEA {rnea} µs, Lagrange {lagrange} µs, "
        "ABA {aba} µs, M⁻¹ {mm} µs.",
    },
    "cost_note": {
        "pt": "As contagens diferem do slide (robôs gerais, cinemática incluída, forma na "
        "origem da base), mas a forma é a mesma: linear contra n⁴.",
        "en": "The counts differ from the slide (general robots, kinematics included, "
        "base-origin form), but the shape is the same: linear against n⁴.",
    },
    # ------------------------------------------------------------------ ABA
    "folder_aba": {"pt": "ABA", "en": "ABA"},
    "aba_intro": {
        "pt": "Aula 14: corpos articulados, forma dos slides (eixos do mundo, ponto O_i), "
        "f_i = P_i α_i + β_i.",
        "en": "Lesson 14: articulated bodies, slides' form (world axes, point O_i), "
        "f_i = P_i α_i + β_i.",
    },
    "aba_link": {"pt": "Elo mostrado", "en": "Link shown"},
    "aba_D": {
        "pt": "D_i = H_iᵀ P_i H_i de todos os elos [{unit}]",
        "en": "D_i = H_iᵀ P_i H_i of every link [{unit}]",
    },
    "aba_P": {
        "pt": "P_{i} do elo {link} (6×6, linear primeiro) [kg | kg·m; kg·m | kg·m²]",
        "en": "P_{i} of link {link} (6×6, linear first) [kg | kg·m; kg·m | kg·m²]",
    },
    "aba_beta": {
        "pt": "β_{i} do elo {link} = [força; momento em O_i] [N; N·m]",
        "en": "β_{i} of link {link} = [force; moment about O_i] [N; N·m]",
    },
    "aba_qdd": {
        "pt": "θ̈ [{unit}]: linha 1 pelo ABA (O(n)), linha 2 por M⁻¹(τ − Cθ̇ − Fθ̇ − G)",
        "en": "θ̈ [{unit}]: row 1 by the ABA (O(n)), row 2 by M⁻¹(τ − Cθ̇ − Fθ̇ − G)",
    },
    "aba_diff": {"pt": "máx |diferença| = {diff} {unit}", "en": "max |difference| = {diff} {unit}"},
    "unavailable": {
        "pt": "Indisponível neste estado: {reason}",
        "en": "Not available at this state: {reason}",
    },
    "analysis_internal_error": {
        "pt": "Erro interno (registrado no servidor).",
        "en": "Internal error (logged on the server).",
    },
    "no_state": {"pt": "Sem estado ainda.", "en": "No state yet."},
    # ------------------------------------------------------------------ spatial operators
    "folder_spatial": {"pt": "Operadores espaciais", "en": "Spatial operators"},
    "spatial_intro": {
        "pt": "Aula 12: as recursões escritas como matrizes empilhadas (slides 57–60). "
        "Linha 1: pelos operadores; linha 2: valor direto do motor.",
        "en": "Lesson 12: the recursions written as stacked matrices (slides 57–60). "
        "Row 1: from the operators; row 2: the engine's direct value.",
    },
    "id_M": {"pt": "H*Φ*MΦH = M(θ) [{unit}]", "en": "H*Φ*MΦH = M(θ) [{unit}]"},
    "id_Cqd": {"pt": "H*Φ*(MΦa + b) = Cθ̇ [{unit}]", "en": "H*Φ*(MΦa + b) = Cθ̇ [{unit}]"},
    "id_G": {"pt": "H*Φ*MΦEα₀ = G [{unit}]", "en": "H*Φ*MΦEα₀ = G [{unit}]"},
    "id_JT": {
        "pt": "H*Φ*B = Jᵀ [m nas colunas lineares, 1 nas angulares]",
        "en": "H*Φ*B = Jᵀ [m in the linear columns, 1 in the angular ones]",
    },
    "id_left": {"pt": "pelos operadores", "en": "from the operators"},
    "id_right": {"pt": "direto", "en": "direct"},
    "id_diff": {"pt": "máx |diferença| = {diff}", "en": "max |difference| = {diff}"},
    "spatial_big": {
        "pt": "Φ e M são {rows} × {rows} (6n × 6n), H é {rows} × {n}, E e B são {rows} × 6: "
        "grandes demais para mostrar com n = {n} > 3; só as identidades.",
        "en": "Φ and M are {rows} × {rows} (6n × 6n), H is {rows} × {n}, E and B are {rows} × 6: "
        "too big to show for n = {n} > 3; only the identities.",
    },
    "spatial_phi": {
        "pt": "Φ ({rows} × {rows}, adimensional e m)",
        "en": "Φ ({rows} × {rows}, dimensionless and m)",
    },
    "spatial_H": {"pt": "H ({rows} × {n}, adimensional)", "en": "H ({rows} × {n}, dimensionless)"},
    "spatial_Mbig": {
        "pt": "M ({rows} × {rows}, kg, kg·m, kg·m²)",
        "en": "M ({rows} × {rows}, kg, kg·m, kg·m²)",
    },
    # ------------------------------------------------------------------ operational space
    "folder_ops": {"pt": "Espaço operacional", "en": "Operational space"},
    "ops_intro": {
        "pt": "Aula 15: M̄ẍ + C̄ẋ + F̄ẋ + Ḡ = f, f = J⁻ᵀτ (slides 66–68); tarefa {task}.",
        "en": "Lesson 15: M̄ẍ + C̄ẋ + F̄ẋ + Ḡ = f, f = J⁻ᵀτ (slides 66–68); task {task}.",
    },
    "task_full": {
        "pt": "completa [posição; orientação] (linhas lineares em m, angulares em rad)",
        "en": "full [position; orientation] (linear rows in m, angular rows in rad)",
    },
    "task_planar": {
        "pt": "planar (x₁, x₂ em m; ângulo em rad)",
        "en": "planar (x₁, x₂ in m; angle in rad)",
    },
    "ops_unavailable": {
        "pt": "Espaço operacional indisponível para este robô/estado: {reason}",
        "en": "Operational space not available for this robot/state: {reason}",
    },
    "ops_Mbar": {
        "pt": "M̄ = J⁻ᵀ M J⁻¹ [kg nas linhas lineares, kg·m² nas angulares, kg·m cruzado]",
        "en": "M̄ = J⁻ᵀ M J⁻¹ [kg in the linear rows, kg·m² in the angular ones, kg·m across]",
    },
    "ops_Cbar": {"pt": "C̄ẋ [N; N·m]", "en": "C̄ẋ [N; N·m]"},
    "ops_Fbar": {"pt": "F̄ẋ (atrito viscoso) [N; N·m]", "en": "F̄ẋ (viscous friction) [N; N·m]"},
    "ops_Gbar": {"pt": "Ḡ = J⁻ᵀG [N; N·m]", "en": "Ḡ = J⁻ᵀG [N; N·m]"},
    "ops_f": {"pt": "f = J⁻ᵀτ [N; N·m]", "en": "f = J⁻ᵀτ [N; N·m]"},
    "ops_cond": {
        "pt": "κ(J) = {cond} (adimensional; depende da unidade de comprimento)",
        "en": "κ(J) = {cond} (dimensionless; depends on the length unit)",
    },
    "ops_singular": {
        "pt": "⚠ Perto de uma singularidade: κ(J) = {cond} > {limit}. M̄ cresce sem limite "
        "numa direção e J⁻ᵀτ amplifica erros.",
        "en": "⚠ Near a singularity: κ(J) = {cond} > {limit}. M̄ grows without bound in one "
        "direction and J⁻ᵀτ amplifies errors.",
    },
    "push_force": {
        "pt": "Empurrão: força F no efetuador [N]",
        "en": "Push: force F on the end effector [N]",
    },
    "push_moment": {
        "pt": "Empurrão: momento T no efetuador [N·m]",
        "en": "Push: moment T on the end effector [N·m]",
    },
    "push_planar": {
        "pt": "Empurrão f = (F₁ [N], F₂ [N], T [N·m])",
        "en": "Push f = (F₁ [N], F₂ [N], T [N·m])",
    },
    "push_hint": {
        "pt": "Em coordenadas da tarefa. Braço em repouso, gravidade compensada: τ = G + Jᵀf.",
        "en": "In task coordinates. Arm at rest, gravity compensated: τ = G + Jᵀf.",
    },
    "push_title": {
        "pt": "Experimento do empurrão (θ̇ = 0, τ = G + Jᵀf, f = {f})",
        "en": "Push experiment (θ̇ = 0, τ = G + Jᵀf, f = {f})",
    },
    "push_rows": {
        "pt": "ẍ [m/s²; rad/s²]: linha 1 M̄⁻¹f (tarefa), linha 2 J θ̈ com θ̈ da dinâmica direta",
        "en": "ẍ [m/s²; rad/s²]: row 1 M̄⁻¹f (task), row 2 J θ̈ with θ̈ from forward dynamics",
    },
    "push_diff": {
        "pt": "máx |diferença| = {diff} m/s² (ou rad/s²)",
        "en": "max |difference| = {diff} m/s² (or rad/s²)",
    },
    "push_bad": {
        "pt": "O empurrão precisa de números finitos.",
        "en": "The push needs finite numbers.",
    },
    # ------------------------------------------------------------------ units
    "unit_M_revolute": {"pt": "kg·m²", "en": "kg·m²"},
    "unit_M_mixed": {
        "pt": "kg·m² (rot.), kg·m (misto), kg (prism.)",
        "en": "kg·m² (rev.), kg·m (mixed), kg (prism.)",
    },
    "unit_tau_revolute": {"pt": "N·m", "en": "N·m"},
    "unit_tau_mixed": {"pt": "N·m (rot.) / N (prism.)", "en": "N·m (rev.) / N (prism.)"},
    "unit_qdd_revolute": {"pt": "rad/s²", "en": "rad/s²"},
    "unit_qdd_mixed": {
        "pt": "rad/s² (rot.) / m/s² (prism.)",
        "en": "rad/s² (rev.) / m/s² (prism.)",
    },  # ---------------------------------------------------------------- status
    "status_ready": {"pt": "Pronto: {title}.", "en": "Ready: {title}."},
    "error": {
        "pt": "**Erro** — nada foi alterado. Motivo: {reason}",
        "en": "**Error** — nothing was changed. Reason: {reason}",
    },
    "internal_error": {
        "pt": "**Erro interno** — nada foi alterado e a sessão continua; detalhes no terminal do servidor.",
        "en": "**Internal error** — nothing was changed and the session goes on; details in the server's terminal.",
    },
    # ------------------------------------------------------------------ typed inputs (guard)
    "lesson_not_finite": {
        "pt": "A resposta precisa de números finitos (nan, inf ou um número grande demais, como 1e999, não valem).",
        "en": "The answer needs finite numbers (nan, inf or a number too large, such as 1e999, do not count).",
    },
}


def t(key: str, lang: str, **fields: object) -> str:
    """The text ``key`` in language ``lang`` with its ``{fields}`` filled in.

    Raises:
        KeyError: an unknown key or language (a bug in the lab, not a user error).
    """
    text = TEXT[key][lang]
    return text.format(**fields) if fields else text


def placeholders(text: str) -> set[str]:
    """The names of the ``{fields}`` of a format string."""
    return {name for _, name, _, _ in string.Formatter().parse(text) if name}
