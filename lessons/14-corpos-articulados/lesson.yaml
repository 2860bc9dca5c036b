id: 14
title: {pt: "Dinâmica direta em O(n): corpos articulados", en: "Forward dynamics in O(n): articulated bodies"}
syllabus: 14
slides: [62, 65]
robot: planar_3r
lab:
  q: [0.6, -1.2, 0.9]
  qd: [0.0, 0.0, 0.0]
  controller: none
  gravity: true
  friction: false
  fd_method: aba
  panels: [aba, cost, plots]
  plots: [theta]

steps:
  - id: at-rest
    text:
      pt: "Braço 3R parado em θ = (0,6; −1,2; 0,9) rad, τ = 0. Na pasta aba: D = (0,4833; 0,1554; 0,02417) kg·m², e D₃ = I_c,zz + m₃ r₃² = 0,0061667 + 0,8 · 0,15² = 0,024167 kg·m² é o momento de inércia do elo 3 em torno da junta 3. P₃ é a inércia espacial M₃ do último elo, e o θ̈ do ABA coincide com o de M⁻¹(τ − G)."
      en: "3R arm at rest at θ = (0.6, −1.2, 0.9) rad, τ = 0. In the aba folder: D = (0.4833, 0.1554, 0.02417) kg·m², and D₃ = I_c,zz + m₃ r₃² = 0.0061667 + 0.8 · 0.15² = 0.024167 kg·m² is the moment of inertia of link 3 about joint 3. P₃ is the last link's spatial inertia M₃, and the θ̈ of the ABA agrees with that of M⁻¹(τ − G)."
    setup: {q: [0.6, -1.2, 0.9], qd: [0.0, 0.0, 0.0], controller: none, fd_method: aba, play: false}
  - id: in-motion
    text:
      pt: "Solte o braço de θ = (−1,0; −0,4; −0,3) rad, com os elos pendendo (τ = 0, simulado pelo ABA). D₁ e D₂ mudam com a pose, D₃ não. Os β_i ganham os termos de velocidade: no último elo β₃ = [−m₃ Ω² r_c3; 0], Ω = θ̇₁ + θ̇₂ + θ̇₃, a força centrípeta do elo 3."
      en: "Let the arm go from θ = (−1.0, −0.4, −0.3) rad, with the links hanging (τ = 0, simulated by the ABA). D₁ and D₂ change with the pose, D₃ does not. The β_i pick up the velocity terms: at the last link β₃ = [−m₃ Ω² r_c3; 0], Ω = θ̇₁ + θ̇₂ + θ̇₃, the centripetal force of link 3."
    setup: {q: [-1.0, -0.4, -0.3], qd: [0.0, 0.0, 0.0], controller: none, fd_method: aba, play: true}
  - id: switch-route
    text:
      pt: "O mesmo movimento, agora com “Dinâmica direta θ̈ =” em M⁻¹(τ − Cθ̇ − Fθ̇ − G) (O(n³)). Troque de volta para ABA (O(n)) durante a simulação: o movimento não muda; os dois θ̈ diferem só no arredondamento (abaixo de 10⁻¹³ rad/s²)."
      en: "The same motion, now with “Forward dynamics θ̈ =” set to M⁻¹(τ − Cθ̇ − Fθ̇ − G) (O(n³)). Switch back to ABA (O(n)) during the simulation: the motion does not change; the two θ̈ differ only by rounding (below 10⁻¹³ rad/s²)."
    setup: {q: [-1.0, -0.4, -0.3], qd: [0.0, 0.0, 0.0], controller: none, fd_method: mass_matrix, play: true}
  - id: fast-start
    text:
      pt: "Da mesma pose, uma partida rápida, θ̇ = (0,5; −1,0; 1,5) rad/s. É aqui que o deslize dos slides (P_{i+1} a_i no lugar de P_{i+1} a_{i+1}) faria diferença: com o braço parado os a_i são nulos e o erro não apareceria. O ABA do app usa a_{i+1} e continua igual a M⁻¹."
      en: "From the same pose, a fast start, θ̇ = (0.5, −1.0, 1.5) rad/s. This is where the slides' slip (P_{i+1} a_i instead of P_{i+1} a_{i+1}) would matter: with the arm at rest all a_i are zero and the error would not show. The app's ABA uses a_{i+1} and stays equal to M⁻¹."
    setup: {q: [-1.0, -0.4, -0.3], qd: [0.5, -1.0, 1.5], controller: none, fd_method: aba, play: true}
  - id: puma-cost
    text:
      pt: "Puma 560, seis juntas, na pose qn. Na pasta aba os seis D_i e os dois θ̈; na pasta de custo, rode a contagem para n = 1…12 e compare como crescem os tempos do RNEA, de Lagrange, do ABA e de M⁻¹. Olhe as inclinações, não os valores absolutos (em Python o custo fixo de cada chamada pesa muito)."
      en: "Puma 560, six joints, in the qn pose. In the aba folder the six D_i and both θ̈; in the cost folder, run the count for n = 1…12 and compare how the times of RNEA, Lagrange, ABA and M⁻¹ grow. Look at the slopes, not the absolute values (in Python the fixed cost of each call weighs a lot)."
    setup: {robot: puma560, controller: none, fd_method: aba, panels: [aba, cost], play: false}

exercises:
  - id: qdd-by-aba
    text:
      pt: "O braço planar 3R está parado em θ = ({q1}; {q2}; {q3}) rad e os motores aplicam τ = ({tau1}; {tau2}; {tau3}) N·m. Calcule θ̈ pelo algoritmo dos corpos articulados (vetor de 3 entradas)."
      en: "The planar 3R arm is at rest at θ = ({q1}, {q2}, {q3}) rad and the motors apply τ = ({tau1}, {tau2}, {tau3}) N·m. Compute θ̈ by the articulated-body algorithm (a vector of 3 entries)."
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      q3: {min: -1.5, max: 1.5, digits: 2}
      tau1: {min: 5.0, max: 15.0, digits: 1}
      tau2: {min: -5.0, max: 5.0, digits: 1}
      tau3: {min: -1.0, max: 1.0, digits: 2}
    answer:
      quantity: aba
      q: [q1, q2, q3]
      qd: [0.0, 0.0, 0.0]
      tau: [tau1, tau2, tau3]
    unit: "rad/s²"
    tolerance: {rel: 2.0e-3, abs: 1.0e-3}
    hint:
      pt: "Parado, V_i = 0, a_i = b_i = 0 e β_i só carrega os torques. Passo 2: P₃ = M₃, depois P₂ e P₁ pela fórmula de g_p, com D_i = H_iᵀ P_i H_i. Passo 3, de α₀ = [−g; 0]: θ̈_i = (τ_i − H_iᵀ P_i Φ α_{i−1} − H_iᵀ β_i)/D_i. Confira com M⁻¹(τ − G): o resultado tem de ser o mesmo."
      en: "At rest, V_i = 0, a_i = b_i = 0 and β_i only carries the torques. Step 2: P₃ = M₃, then P₂ and P₁ by the formula of g_p, with D_i = H_iᵀ P_i H_i. Step 3, from α₀ = [−g; 0]: θ̈_i = (τ_i − H_iᵀ P_i Φ α_{i−1} − H_iᵀ β_i)/D_i. Check with M⁻¹(τ − G): the result must be the same."
    solution:
      pt: "As três varreduras dão θ̈ = {answer} rad/s², igual a M⁻¹(τ − G) até o arredondamento."
      en: "The three sweeps give θ̈ = {answer} rad/s², equal to M⁻¹(τ − G) up to rounding."

  - id: d-last-link
    text:
      pt: "No braço 3R, troque o último elo: massa m₃ = {m3} kg com o centro de massa a r₃ = {r3} m do eixo da junta 3, ao longo do elo, mantendo I_c,zz = 0,0061667 kg·m² em torno do centro de massa. Quanto vale D₃ = H₃ᵀ P₃ H₃ em θ = ({q1}; {q2}; {q3}) rad?"
      en: "On the 3R arm, change the last link: mass m₃ = {m3} kg with the centre of mass at r₃ = {r3} m from the axis of joint 3, along the link, keeping I_c,zz = 0.0061667 kg·m² about the centre of mass. What is D₃ = H₃ᵀ P₃ H₃ at θ = ({q1}, {q2}, {q3}) rad?"
    params:
      m3: {min: 0.3, max: 2.0, digits: 2}
      r3: {min: 0.05, max: 0.3, digits: 3}
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      q3: {min: -1.5, max: 1.5, digits: 2}
    answer:
      quantity: aba_trace.D
      q: [q1, q2, q3]
      qd: [0.0, 0.0, 0.0]
      tau: [0.0, 0.0, 0.0]
      edits: {link3: {mass: m3, com: [r3, 0.0, 0.0]}}
      entry: [2]
    unit: "kg·m²"
    tolerance: {rel: 1.0e-3, abs: 1.0e-6}
    hint:
      pt: "P₃ = M₃, a inércia espacial do último elo em O₃; H₃ = [0; h₃] escolhe o bloco I₃^O na direção do eixo. Eixos paralelos: D₃ = I_c,zz + m₃ r₃². A pose não entra."
      en: "P₃ = M₃, the spatial inertia of the last link at O₃; H₃ = [0; h₃] picks the block I₃^O along the axis. Parallel axes: D₃ = I_c,zz + m₃ r₃². The pose does not enter."
    solution:
      pt: "D₃ = 0,0061667 + {m3} · {r3}² = {answer} kg·m², em qualquer θ (é também M₃₃)."
      en: "D₃ = 0.0061667 + {m3} · {r3}² = {answer} kg·m², at any θ (it is also M₃₃)."

  - id: p-last-link-entry
    text:
      pt: "No braço 3R (m₃ = 0,8 kg, centro de massa a r₃ = 0,15 m da junta 3, ao longo do elo), em θ = ({q1}; {q2}; {q3}) rad, calcule a entrada de P₃ que leva a aceleração vertical v̇_z de O₃ ao momento T_y (eixos do mundo: x horizontal, z para cima, juntas ao longo de −y). Com f = [F_x, F_y, F_z, T_x, T_y, T_z] e α = [v̇_x, v̇_y, v̇_z, ω̇_x, ω̇_y, ω̇_z], é a linha 5, coluna 3."
      en: "On the 3R arm (m₃ = 0.8 kg, centre of mass at r₃ = 0.15 m from joint 3, along the link), at θ = ({q1}, {q2}, {q3}) rad, compute the entry of P₃ that takes the vertical acceleration v̇_z of O₃ to the moment T_y (world axes: x horizontal, z up, joints along −y). With f = [F_x, F_y, F_z, T_x, T_y, T_z] and α = [v̇_x, v̇_y, v̇_z, ω̇_x, ω̇_y, ω̇_z], it is row 5, column 3."
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      q3: {min: -1.5, max: 1.5, digits: 2}
    answer:
      quantity: aba_trace.P
      q: [q1, q2, q3]
      qd: [0.0, 0.0, 0.0]
      tau: [0.0, 0.0, 0.0]
      link: 3
      entry: [4, 2]
    unit: "kg·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-5}
    hint:
      pt: "P₃ = M₃; a entrada está no bloco m₃ r_c3× (linha y, coluna z do produto vetorial): (r×)_yz = −r_x. O elo 3 faz o ângulo φ = θ₁ + θ₂ + θ₃ com a horizontal, então r_c3 = 0,15 (cos φ; 0; sen φ) m."
      en: "P₃ = M₃; the entry is in the block m₃ r_c3× (row y, column z of the cross product): (r×)_yz = −r_x. Link 3 makes the angle φ = θ₁ + θ₂ + θ₃ with the horizontal, so r_c3 = 0.15 (cos φ, 0, sin φ) m."
    solution:
      pt: "P₃(5, 3) = −m₃ r_x = −0,8 · 0,15 · cos({q1} + {q2} + {q3}) = {answer} kg·m."
      en: "P₃(5, 3) = −m₃ r_x = −0.8 · 0.15 · cos({q1} + {q2} + {q3}) = {answer} kg·m."

  - id: beta-last-link
    text:
      pt: "No mesmo braço 3R, em θ = ({q1}; {q2}; {q3}) rad e θ̇ = ({qd1}; {qd2}; {qd3}) rad/s, sem força na ponta, qual a componente F_x (horizontal) de β₃?"
      en: "On the same 3R arm, at θ = ({q1}, {q2}, {q3}) rad and θ̇ = ({qd1}, {qd2}, {qd3}) rad/s, with no force at the tip, what is the F_x (horizontal) component of β₃?"
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      q3: {min: -1.5, max: 1.5, digits: 2}
      qd1: {min: -2.0, max: 2.0, digits: 2}
      qd2: {min: -2.0, max: 2.0, digits: 2}
      qd3: {min: -2.0, max: 2.0, digits: 2}
    answer:
      quantity: aba_trace.beta
      q: [q1, q2, q3]
      qd: [qd1, qd2, qd3]
      tau: [0.0, 0.0, 0.0]
      link: 3
      entry: [0]
    unit: "N"
    tolerance: {rel: 1.0e-3, abs: 1.0e-5}
    hint:
      pt: "β₃ = b₃ + Φ* f_ext = b₃ = [m₃ ω₃ × (ω₃ × r_c3); ω₃ × I₃^O ω₃]. No plano, ω₃ ⊥ r_c3 e ω₃ × (ω₃ × r) = −Ω² r, com Ω = θ̇₁ + θ̇₂ + θ̇₃."
      en: "β₃ = b₃ + Φ* f_ext = b₃ = [m₃ ω₃ × (ω₃ × r_c3); ω₃ × I₃^O ω₃]. In the plane, ω₃ ⊥ r_c3 and ω₃ × (ω₃ × r) = −Ω² r, with Ω = θ̇₁ + θ̇₂ + θ̇₃."
    solution:
      pt: "β₃,x = −m₃ Ω² r₃ cos φ = −0,8 · ({qd1} + {qd2} + {qd3})² · 0,15 · cos({q1} + {q2} + {q3}) = {answer} N."
      en: "β₃,x = −m₃ Ω² r₃ cos φ = −0.8 · ({qd1} + {qd2} + {qd3})² · 0.15 · cos({q1} + {q2} + {q3}) = {answer} N."

checks:
  - id: aba-vs-minv-3r
    text:
      pt: "Dinâmica direta do 3R em movimento pelos dois caminhos: ABA (O(n)) = M⁻¹(τ − Cθ̇ − G) (O(n³)); θ̈ da ordem de 10 rad/s², κ(M) ≈ 80."
      en: "3R forward dynamics in motion by both routes: ABA (O(n)) = M⁻¹(τ − Cθ̇ − G) (O(n³)); θ̈ of order 10 rad/s², κ(M) ≈ 80."
    a: {quantity: aba, q: [0.2, 0.9, -1.4], qd: [-0.7, 1.1, 0.4], tau: [3.0, -1.5, 0.4]}
    b: {quantity: mass_matrix_forward, q: [0.2, 0.9, -1.4], qd: [-0.7, 1.1, 0.4], tau: [3.0, -1.5, 0.4]}
    tolerance: 1.0e-10
  - id: aba-vs-minv-puma
    text:
      pt: "O mesmo no Puma 560 (seis juntas, com rotores e atrito viscoso): ABA = M⁻¹(τ − Cθ̇ − Fθ̇ − G)."
      en: "The same on the Puma 560 (six joints, with rotors and viscous friction): ABA = M⁻¹(τ − Cθ̇ − Fθ̇ − G)."
    a: {quantity: aba, robot: puma560, q: [0.3, 0.8, -2.6, 0.4, 0.7, -0.5], qd: [0.4, -0.3, 0.6, 1.0, -0.8, 0.5], tau: [2.0, 30.0, 10.0, 0.5, 0.3, 0.1]}
    b: {quantity: mass_matrix_forward, robot: puma560, q: [0.3, 0.8, -2.6, 0.4, 0.7, -0.5], qd: [0.4, -0.3, 0.6, 1.0, -0.8, 0.5], tau: [2.0, 30.0, 10.0, 0.5, 0.3, 0.1]}
    tolerance: 1.0e-10
  - id: round-trip-3r
    text:
      pt: "RNEA(θ, θ̇, ABA(τ)) = τ no 3R: o Newton–Euler aplicado a θ̈ = (−9,5144561…; −5,2902922…; 11,4450750…) rad/s², o que o ABA dá para τ = (3; −1,5; 0,4) N·m, devolve esse τ."
      en: "RNEA(θ, θ̇, ABA(τ)) = τ on the 3R: Newton–Euler applied to θ̈ = (−9.5144561…, −5.2902922…, 11.4450750…) rad/s², what the ABA gives for τ = (3, −1.5, 0.4) N·m, returns that τ."
    a: {quantity: round_trip.rnea_of_aba, q: [0.2, 0.9, -1.4], qd: [-0.7, 1.1, 0.4], tau: [3.0, -1.5, 0.4]}
    b: {value: [3.0, -1.5, 0.4]}
    tolerance: 1.0e-10
  - id: round-trip-puma
    text:
      pt: "RNEA(θ, θ̇, ABA(τ)) = τ no Puma 560, com τ = (2; 30; 10; 0,5; 0,3; 0,1) N·m."
      en: "RNEA(θ, θ̇, ABA(τ)) = τ on the Puma 560, with τ = (2, 30, 10, 0.5, 0.3, 0.1) N·m."
    a: {quantity: round_trip.rnea_of_aba, robot: puma560, q: [0.3, 0.8, -2.6, 0.4, 0.7, -0.5], qd: [0.4, -0.3, 0.6, 1.0, -0.8, 0.5], tau: [2.0, 30.0, 10.0, 0.5, 0.3, 0.1]}
    b: {value: [2.0, 30.0, 10.0, 0.5, 0.3, 0.1]}
    tolerance: 1.0e-10
  - id: p-last-equals-m-last-3r
    text:
      pt: "Condição de contorno P_n = M_n no 3R em movimento: P₃ da varredura para trás do ABA = a inércia espacial do elo 3 em O₃, montada da massa, do centro de massa e de I_c."
      en: "Boundary condition P_n = M_n on the 3R in motion: P₃ from the ABA's backward sweep = the spatial inertia of link 3 at O₃, assembled from the mass, the centre of mass and I_c."
    a: {quantity: aba_trace.P, q: [0.2, 0.9, -1.4], qd: [-0.7, 1.1, 0.4], tau: [3.0, -1.5, 0.4], link: 3}
    b: {quantity: link_spatial_inertia, q: [0.2, 0.9, -1.4], link: 3}
    tolerance: 1.0e-12
  - id: p-last-equals-m-last-puma
    text:
      pt: "P₆ = M₆ no Puma 560 (a inércia do rotor I_m N² h hᵀ entra nos dois lados)."
      en: "P₆ = M₆ on the Puma 560 (the rotor inertia I_m N² h hᵀ enters both sides)."
    a: {quantity: aba_trace.P, robot: puma560, q: [0.3, 0.8, -2.6, 0.4, 0.7, -0.5], qd: [0.4, -0.3, 0.6, 1.0, -0.8, 0.5], tau: [2.0, 30.0, 10.0, 0.5, 0.3, 0.1], link: 6}
    b: {quantity: link_spatial_inertia, robot: puma560, q: [0.3, 0.8, -2.6, 0.4, 0.7, -0.5], link: 6}
    tolerance: 1.0e-12
  - id: d-last-equals-m33
    text:
      pt: "D₃ do ABA = M₃₃ da matriz de massa por Lagrange: para a última junta, a inércia articulada e a composta são a mesma."
      en: "D₃ from the ABA = M₃₃ of the mass matrix by Lagrange: for the last joint, the articulated and the composite inertia are the same."
    a: {quantity: aba_trace.D, q: [0.2, 0.9, -1.4], qd: [-0.7, 1.1, 0.4], tau: [3.0, -1.5, 0.4], entry: [2]}
    b: {quantity: mass_matrix, q: [0.2, 0.9, -1.4], entry: [2, 2]}
    tolerance: 1.0e-12
  - id: d-last-closed-form
    text:
      pt: "D₃ = I_c,zz + m₃ r₃² = 0,006166666667 + 0,8 · 0,15² = 0,024166666667 kg·m² (números do URDF), em qualquer pose."
      en: "D₃ = I_c,zz + m₃ r₃² = 0.006166666667 + 0.8 · 0.15² = 0.024166666667 kg·m² (the URDF's numbers), in any pose."
    a: {quantity: aba_trace.D, q: [0.6, -1.2, 0.9], qd: [0.5, -1.0, 1.5], tau: [1.0, -2.0, 0.5], entry: [2]}
    b: {value: 0.024166666667}
    tolerance: 1.0e-12
