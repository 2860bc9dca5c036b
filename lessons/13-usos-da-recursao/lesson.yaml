id: 13
title: {pt: "Usos do algoritmo recursivo", en: "Uses of the recursive algorithm"}
syllabus: 13
slides: [61, 61]
robot: planar_2r
lab:
  q: [0.4, -0.9]
  qd: [0.0, 0.0]
  controller: computed_torque
  gains: {K_p: 100.0, K_d: 20.0}
  model_error: 0
  gravity: true
  friction: false
  panels: [plots, split]
  plots: [theta, tracking]

steps:
  - id: exact-model
    text:
      pt: "Torque calculado (uso 1 do slide 61: a recursão com θ̈ = v), K_p = 100 s⁻², K_d = 20 s⁻¹, modelo exato, seguindo θ_d = θ_início + 0,3 sen(2π · 0,5 t) rad. O braço parte parado e θ̇_d(0) ≈ 0,94 rad/s: no gráfico de rastreamento o erro θ_d − θ sobe a uns 0,035 rad em t ≈ 0,1 s e some em meio segundo; depois fica em zero."
      en: "Computed torque (use 1 of slide 61: the recursion with θ̈ = v), K_p = 100 s⁻², K_d = 20 s⁻¹, exact model, tracking θ_d = θ_start + 0.3 sin(2π · 0.5 t) rad. The arm starts at rest and θ̇_d(0) ≈ 0.94 rad/s: in the tracking plot the error θ_d − θ rises to about 0.035 rad at t ≈ 0.1 s and dies out within half a second; after that it stays at zero."
    setup: {q: [0.4, -0.9], qd: [0.0, 0.0], controller: computed_torque, gains: {K_p: 100.0, K_d: 20.0}, model_error: 0, play: true}
  - id: wrong-mass
    text:
      pt: "Mesmo controlador, agora com a massa do último elo 20 % maior no modelo do controlador (m̂₂ = 1,8 kg, o braço tem 1,5 kg). θ̈ ≠ v e o erro não some: oscila com amplitude perto de 0,03 rad na junta 2 e de 0,007 rad na junta 1."
      en: "Same controller, now with the last link's mass 20 % too large in the controller's model (m̂₂ = 1.8 kg, the arm has 1.5 kg). θ̈ ≠ v and the error does not go away: it oscillates with an amplitude near 0.03 rad at joint 2 and 0.007 rad at joint 1."
    setup: {q: [0.4, -0.9], qd: [0.0, 0.0], controller: computed_torque, gains: {K_p: 100.0, K_d: 20.0}, model_error: 20, play: true}
  - id: other-way
    text:
      pt: "Erro de −20 % (m̂₂ = 1,2 kg): o erro chega a uns 0,04 rad, maior que com +20 %. Experimente +50 % no controle deslizante: cerca de 0,06 rad. O efeito cresce com o erro, mas não é simétrico."
      en: "An error of −20 % (m̂₂ = 1.2 kg): the error reaches about 0.04 rad, more than with +20 %. Try +50 % on the slider: about 0.06 rad. The effect grows with the error, but it is not symmetric."
    setup: {q: [0.4, -0.9], qd: [0.0, 0.0], controller: computed_torque, gains: {K_p: 100.0, K_d: 20.0}, model_error: -20, play: true}
  - id: higher-gains
    text:
      pt: "De volta a +20 %, agora com K_p = 400 s⁻² e K_d = 40 s⁻¹ (ainda amortecimento crítico). O erro cai cerca de quatro vezes, para uns 0,007 rad: ë + K_d ė + K_p e = η, e com η lento e ≈ η / K_p."
      en: "Back to +20 %, now with K_p = 400 s⁻² and K_d = 40 s⁻¹ (still critical damping). The error drops about four times, to about 0.007 rad: ë + K_d ė + K_p e = η, and with a slow η, e ≈ η / K_p."
    setup: {q: [0.4, -0.9], qd: [0.0, 0.0], controller: computed_torque, gains: {K_p: 400.0, K_d: 40.0}, model_error: 20, play: true}
  - id: pd-gravity
    text:
      pt: "PD + compensação de gravidade (uso 2: Ĝ pela recursão com θ̇ = θ̈ = 0), K_p = 50 N·m/rad, K_d = 10 N·m·s/rad, segurando a pose inicial, com um empurrão θ̇ = (2; −2) rad/s e o mesmo erro de +20 %. O braço volta, mas fica um desvio permanente e ≈ K_p⁻¹(G − Ĝ), cerca de −0,021 rad na junta 2. Com 0 % o desvio some."
      en: "PD + gravity compensation (use 2: Ĝ by the recursion with θ̇ = θ̈ = 0), K_p = 50 N·m/rad, K_d = 10 N·m·s/rad, holding the start pose, with a push θ̇ = (2, −2) rad/s and the same +20 % error. The arm comes back, but a permanent offset e ≈ K_p⁻¹(G − Ĝ) remains, about −0.021 rad at joint 2. With 0 % the offset goes away."
    setup: {q: [0.4, -0.9], qd: [2.0, -2.0], controller: pd_gravity, gains: {K_p: 50.0, K_d: 10.0}, model_error: 20, play: true}

exercises:
  - id: gravity-by-recursion
    text:
      pt: "Uso 2 do slide 61: rode a recursão no braço 2R com θ̇ = θ̈ = 0, f_ext = 0 e α₀ = [−g; 0] (π₄ = 24,525 N·m, π₅ = 5,886 N·m). Que torque τ₁ ela devolve em θ = ({q1}; {q2}) rad?"
      en: "Use 2 of slide 61: run the recursion on the 2R arm with θ̇ = θ̈ = 0, f_ext = 0 and α₀ = [−g; 0] (π₄ = 24.525 N·m, π₅ = 5.886 N·m). Which torque τ₁ does it return at θ = ({q1}, {q2}) rad?"
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
    answer:
      quantity: recursion.gravity
      q: [q1, q2]
      entry: [0]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-3}
    hint:
      pt: "Com tudo parado só α₀ alimenta a recursão, e o resultado é G(θ). No 2R, G₁ = −π₄ sen θ₁ + π₅ cos(θ₁ + θ₂)."
      en: "With everything at rest only α₀ feeds the recursion, and the result is G(θ). On the 2R, G₁ = −π₄ sin θ₁ + π₅ cos(θ₁ + θ₂)."
    solution:
      pt: "τ₁ = G₁ = −24,525 sen({q1}) + 5,886 cos({q1} + {q2}) = {answer} N·m."
      en: "τ₁ = G₁ = −24.525 sin({q1}) + 5.886 cos({q1} + {q2}) = {answer} N·m."

  - id: jacobian-transpose-wrench
    text:
      pt: "Uso 3: o efetuador do braço 2R (l₁ = 1 m, l₂ = 0,8 m) empurra o ambiente com a força F = ({fx}; 0; {fz}) N e o momento T = (0; {ty}; 0) N·m (eixos do mundo, z para cima, juntas ao longo de y), parado em θ = ({q1}; {q2}) rad e sem gravidade (α₀ = 0). Que torque τ₁ a recursão com f_ext = [F; T] devolve?"
      en: "Use 3: the end effector of the 2R arm (l₁ = 1 m, l₂ = 0.8 m) pushes on the environment with the force F = ({fx}, 0, {fz}) N and the moment T = (0, {ty}, 0) N·m (world axes, z up, joints along y), at rest at θ = ({q1}, {q2}) rad and with no gravity (α₀ = 0). Which torque τ₁ does the recursion with f_ext = [F; T] return?"
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      fx: {min: -20.0, max: 20.0, digits: 1}
      fz: {min: -20.0, max: 20.0, digits: 1}
      ty: {min: -3.0, max: 3.0, digits: 2}
    answer:
      quantity: recursion.jacobian_transpose_times
      q: [q1, q2]
      wrench: [fx, 0.0, fz, 0.0, ty, 0.0]
      entry: [0]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-3}
    hint:
      pt: "τ = Jᵀ f_ext, a estática do braço. Linha 1: τ₁ = (l₁ cos θ₁ + l₂ sen θ₁₂) F_x + (−l₁ sen θ₁ + l₂ cos θ₁₂) F_z + T_y, com θ₁₂ = θ₁ + θ₂."
      en: "τ = Jᵀ f_ext, the arm's statics. Row 1: τ₁ = (l₁ cos θ₁ + l₂ sin θ₁₂) F_x + (−l₁ sin θ₁ + l₂ cos θ₁₂) F_z + T_y, with θ₁₂ = θ₁ + θ₂."
    solution:
      pt: "τ₁ = (cos({q1}) + 0,8 sen({q1} + {q2})) · {fx} + (−sen({q1}) + 0,8 cos({q1} + {q2})) · {fz} + {ty} = {answer} N·m."
      en: "τ₁ = (cos({q1}) + 0.8 sin({q1} + {q2})) · {fx} + (−sin({q1}) + 0.8 cos({q1} + {q2})) · {fz} + {ty} = {answer} N·m."

  - id: jacobian-times
    text:
      pt: "Uso 4: rode só a varredura para frente do braço 2R com θ̈ = 0, α₀ = 0 e θ̇ = q = ({x1}; {x2}) rad/s, em θ = ({q1}; {q2}) rad. Qual a componente horizontal v_x (eixo x do mundo) da velocidade V_{n+1} = J q do efetuador?"
      en: "Use 4: run only the forward sweep of the 2R arm with θ̈ = 0, α₀ = 0 and θ̇ = q = ({x1}, {x2}) rad/s, at θ = ({q1}, {q2}) rad. What is the horizontal component v_x (world x axis) of the end-effector velocity V_{n+1} = J q?"
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      x1: {min: -2.0, max: 2.0, digits: 2}
      x2: {min: -2.0, max: 2.0, digits: 2}
    answer:
      quantity: recursion.jacobian_times
      q: [q1, q2]
      x: [x1, x2]
      entry: [0]
    unit: "m/s"
    tolerance: {rel: 1.0e-3, abs: 1.0e-4}
    hint:
      pt: "V_{n+1} = J(θ) q. Primeira linha: v_x = (l₁ cos θ₁ + l₂ sen θ₁₂) q₁ + l₂ sen θ₁₂ q₂, l₁ = 1 m, l₂ = 0,8 m."
      en: "V_{n+1} = J(θ) q. First row: v_x = (l₁ cos θ₁ + l₂ sin θ₁₂) q₁ + l₂ sin θ₁₂ q₂, l₁ = 1 m, l₂ = 0.8 m."
    solution:
      pt: "v_x = (cos({q1}) + 0,8 sen({q1} + {q2})) · {x1} + 0,8 sen({q1} + {q2}) · {x2} = {answer} m/s."
      en: "v_x = (cos({q1}) + 0.8 sin({q1} + {q2})) · {x1} + 0.8 sin({q1} + {q2}) · {x2} = {answer} m/s."

  - id: tracking-error
    text:
      pt: "Experimento numérico: torque calculado no braço 2R com K_p = 100 s⁻², K_d = 20 s⁻¹, seguindo θ_d = (0,4; −0,9) + 0,3 sen(π t) rad em cada junta, partindo sobre a referência (θ = θ_d(0), θ̇ = θ̇_d(0)), por 5 s com RK4 e Δt = 5 ms. O modelo do controlador tem a massa do último elo {err} % maior. Qual o maior erro max_t max_i |θ_d,i − θ_i|?"
      en: "Numerical experiment: computed torque on the 2R arm with K_p = 100 s⁻², K_d = 20 s⁻¹, tracking θ_d = (0.4, −0.9) + 0.3 sin(π t) rad on each joint, starting on the reference (θ = θ_d(0), θ̇ = θ̇_d(0)), for 5 s with RK4 and Δt = 5 ms. The controller's model has the last link's mass {err} % too large. What is the largest error max_t max_i |θ_d,i − θ_i|?"
    params:
      err: {min: 10.0, max: 40.0, digits: 0}
    answer:
      quantity: simulate.tracking_error
      offset: [0.4, -0.9]
      amplitude: [0.3, 0.3]
      omega: [3.141592653589793, 3.141592653589793]
      duration: 5.0
      dt: 0.005
      controller: computed_torque
      gains: {K_p: 100.0, K_d: 20.0}
      model_error: err
    unit: "rad"
    tolerance: {rel: 1.0e-2, abs: 1.0e-5}
    hint:
      pt: "Não há forma fechada: simule (o laboratório com os mesmos ganhos, A = 0,3 rad, f = 0,5 Hz e o erro de modelo no controle deslizante, ou um script). Para conferir a ordem de grandeza: +20 % dá 0,029 rad, e o erro cresce quase linearmente com x nessa faixa (ë + K_d ė + K_p e = η, η proporcional ao erro de massa). No laboratório o braço parte parado, então descarte o primeiro meio segundo."
      en: "There is no closed form: simulate (the lab with the same gains, A = 0.3 rad, f = 0.5 Hz and the model error on the slider, or a script). To check the order of magnitude: +20 % gives 0.029 rad, and the error grows almost linearly with x in this range (ë + K_d ė + K_p e = η, η proportional to the mass error). In the lab the arm starts at rest, so discard the first half second."
    solution:
      pt: "A simulação dá {answer} rad, quase todo na junta 2. Com o modelo exato seria da ordem de 10⁻⁹ rad."
      en: "The simulation gives {answer} rad, almost all of it at joint 2. With the exact model it would be of order 10⁻⁹ rad."

checks:
  - id: gravity-spatial-3r
    text:
      pt: "Uso 2 no braço espacial 3R: a recursão com θ̇ = θ̈ = 0, f_ext = 0 = G(θ) pelo gradiente da energia potencial."
      en: "Use 2 on the spatial 3R arm: the recursion with θ̇ = θ̈ = 0, f_ext = 0 = G(θ) from the gradient of the potential energy."
    a: {quantity: recursion.gravity, robot: spatial_3r, q: [0.3, -0.5, 1.1]}
    b: {quantity: gravity_vector, robot: spatial_3r, q: [0.3, -0.5, 1.1]}
    tolerance: 1.0e-12
  - id: gravity-2r-closed-form
    text:
      pt: "Uso 2 no 2R: a recursão = a forma fechada G = (−π₄ sθ₁ + π₅ c(θ₁ + θ₂); π₅ c(θ₁ + θ₂))."
      en: "Use 2 on the 2R: the recursion = the closed form G = (−π₄ sθ₁ + π₅ c(θ₁ + θ₂), π₅ c(θ₁ + θ₂))."
    a: {quantity: recursion.gravity, q: [0.4, -0.9]}
    b: {quantity: closed.planar_2r.G, q: [0.4, -0.9]}
    tolerance: 1.0e-12
  - id: jacobian-transpose-puma
    text:
      pt: "Uso 3 no Puma 560: a recursão com f_ext = v = (5; −3; 8; 0,4; −0,2; 0,6) (N, N·m), α₀ = θ̇ = θ̈ = 0 = J(θ)ᵀ v com J montado coluna a coluna."
      en: "Use 3 on the Puma 560: the recursion with f_ext = v = (5, −3, 8, 0.4, −0.2, 0.6) (N, N·m), α₀ = θ̇ = θ̈ = 0 = J(θ)ᵀ v with J assembled column by column."
    a: {quantity: recursion.jacobian_transpose_times, robot: puma560, q: [0.3, 0.8, -2.6, 0.4, 0.7, -0.5], wrench: [5.0, -3.0, 8.0, 0.4, -0.2, 0.6]}
    b: {quantity: direct.jacobian_transpose_times, robot: puma560, q: [0.3, 0.8, -2.6, 0.4, 0.7, -0.5], wrench: [5.0, -3.0, 8.0, 0.4, -0.2, 0.6]}
    tolerance: 1.0e-12
  - id: jacobian-times-spatial-3r
    text:
      pt: "Uso 4 no braço espacial 3R: V_{n+1} da varredura para frente com θ̇ = q, α₀ = θ̈ = 0 = J(θ) q."
      en: "Use 4 on the spatial 3R arm: V_{n+1} of the forward sweep with θ̇ = q, α₀ = θ̈ = 0 = J(θ) q."
    a: {quantity: recursion.jacobian_times, robot: spatial_3r, q: [0.3, -0.5, 1.1], x: [0.7, -1.2, 0.9]}
    b: {quantity: direct.jacobian_times, robot: spatial_3r, q: [0.3, -0.5, 1.1], x: [0.7, -1.2, 0.9]}
    tolerance: 1.0e-12
  - id: jacobian-dot-times-puma
    text:
      pt: "Uso 5 no Puma 560: α_{n+1} da mesma varredura = J̇ q com J̇ por diferença finita central de J ao longo de q (exata a ~1e-8; tolerância 1e-6)."
      en: "Use 5 on the Puma 560: α_{n+1} of the same sweep = J̇ q with J̇ by a central finite difference of J along q (accurate to ~1e-8; tolerance 1e-6)."
    a: {quantity: recursion.jacobian_dot_times, robot: puma560, q: [0.3, 0.8, -2.6, 0.4, 0.7, -0.5], x: [0.4, -0.3, 0.6, 1.0, -0.8, 0.5]}
    b: {quantity: direct.jacobian_dot_times, robot: puma560, q: [0.3, 0.8, -2.6, 0.4, 0.7, -0.5], x: [0.4, -0.3, 0.6, 1.0, -0.8, 0.5]}
    tolerance: 1.0e-6
  - id: computed-torque-exact
    text:
      pt: "Uso 1 com o modelo exato: partindo sobre a referência, o torque calculado segue θ_d = (0,4; −0,9) + 0,3 sen(π t) rad com erro nulo (só o do integrador, ~1e-9 rad, em 5 s com RK4 e Δt = 5 ms)."
      en: "Use 1 with the exact model: starting on the reference, computed torque tracks θ_d = (0.4, −0.9) + 0.3 sin(π t) rad with zero error (only the integrator's, ~1e-9 rad, over 5 s with RK4 and Δt = 5 ms)."
    a: {quantity: simulate.tracking_error, offset: [0.4, -0.9], amplitude: [0.3, 0.3], omega: [3.141592653589793, 3.141592653589793], duration: 5.0, dt: 0.005, controller: computed_torque, gains: {K_p: 100.0, K_d: 20.0}, model_error: 0}
    b: {value: 0.0}
    tolerance: 1.0e-6
