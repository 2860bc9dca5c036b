id: 11
title: {pt: "Newton–Euler recursivo", en: "Recursive Newton–Euler"}
syllabus: 11
slides: [45, 56]
robot: planar_3r
lab:
  q: [0.6, -1.2, 0.9]
  qd: [0.5, -1.0, 1.5]
  controller: none
  gravity: true
  panels: [rnea_steps, cost, split]
  plots: [theta]

steps:
  - id: forward-sweep
    text:
      pt: "Varredura para frente. Estado congelado em θ = (0,6; −1,2; 0,9) rad, θ̇ = (0,5; −1,0; 1,5) rad/s. Na aba Recursão, aperte ▶ três vezes: V₁, V₂, V₃ aparecem como setas. v₁ = 0 (O₁ está na base); como os eixos apontam para −y do mundo, ω₁ = −0,5 ŷ, ω₂ = +0,5 ŷ, ω₃ = −1,0 ŷ rad/s, e v₃ = (−0,254; 0; 0,041) m/s. Nenhum desses números depende de θ̈."
      en: "Forward sweep. State frozen at θ = (0.6, −1.2, 0.9) rad, θ̇ = (0.5, −1.0, 1.5) rad/s. In the Recursion tab, press ▶ three times: V₁, V₂, V₃ appear as arrows. v₁ = 0 (O₁ is at the base); since the axes point along the world's −y, ω₁ = −0.5 ŷ, ω₂ = +0.5 ŷ, ω₃ = −1.0 ŷ rad/s, and v₃ = (−0.254, 0, 0.041) m/s. None of these numbers depends on θ̈."
    setup: {q: [0.6, -1.2, 0.9], qd: [0.5, -1.0, 1.5], controller: none, panels: [rnea_steps], play: false}
  - id: backward-sweep
    text:
      pt: "Varredura para trás. Continue com ▶: f₃, f₂ e f₁, da ponta para a base, cada um somando M_i α_i + b_i ao que vem do elo seguinte, f_i = Φ*_{i+1,i} f_{i+1} + M_i α_i + b_i. O torque da junta é a componente do momento ao longo do eixo, τ_i = h_i · T_i = −T_{i,y} (N·m). Volte com ◀ e veja a equação em uso mudar."
      en: "Backward sweep. Keep pressing ▶: f₃, f₂ and f₁, from the tip to the base, each adding M_i α_i + b_i to what comes from the next link, f_i = Φ*_{i+1,i} f_{i+1} + M_i α_i + b_i. The joint torque is the component of the moment along the axis, τ_i = h_i · T_i = −T_{i,y} (N·m). Step back with ◀ and watch the equation in use change."
    setup: {q: [0.6, -1.2, 0.9], qd: [0.5, -1.0, 1.5], controller: none, panels: [rnea_steps], play: false}
  - id: gravity-lifts-the-base
    text:
      pt: "Gravidade como aceleração da base. O PD + gravidade segura o braço parado (θ̇ = θ̈ = 0). Percorra a varredura: todo α_i vale (0; 0; +9,81) m/s², para cima — é α₀ = [−g; 0] transportado (os slides escrevem [g; 0], sinal trocado). Na volta, F₁ = (0; 0; 34,34) N, o peso total 3,5 kg · 9,81 m/s², e τ = G(θ)."
      en: "Gravity as an acceleration of the base. PD + gravity holds the arm still (θ̇ = θ̈ = 0). Step through the sweep: every α_i is (0, 0, +9.81) m/s², upwards — it is α₀ = [−g; 0] carried along (the slides write [g; 0], the sign flipped). On the way back, F₁ = (0, 0, 34.34) N, the total weight 3.5 kg · 9.81 m/s², and τ = G(θ)."
    setup: {q: [0.6, -1.2, 0.9], qd: [0.0, 0.0, 0.0], controller: pd_gravity, gains: {K_p: 50.0, K_d: 10.0}, panels: [rnea_steps, split], play: true}
  - id: sweeps-in-motion
    text:
      pt: "Em movimento, τ = 0, a partir de θ = (−1,0; 0,3; 0,2) rad: o braço balança, e a cada quadro as duas varreduras são refeitas. As setas de V_i crescem com a velocidade; na parte de α_i aparece a centrípeta ω_{i−1} × (ω_{i−1} × p_{i−1,i}). No plano, a parte angular de a_i, ω_{i−1} × ω_i, é sempre zero: todos os ω_i são paralelos."
      en: "In motion, τ = 0, from θ = (−1.0, 0.3, 0.2) rad: the arm swings, and at every frame both sweeps are redone. The V_i arrows grow with the speed; the centripetal ω_{i−1} × (ω_{i−1} × p_{i−1,i}) shows up in α_i. In the plane, the angular part of a_i, ω_{i−1} × ω_i, is always zero: all the ω_i are parallel."
    setup: {q: [-1.0, 0.3, 0.2], qd: [0.5, -1.0, 1.5], controller: none, panels: [rnea_steps, split], plots: [theta], play: true}
  - id: spatial-arm
    text:
      pt: "Braço espacial 3R (cintura em z, ombro e cotovelo em eixos horizontais). Agora os ω_i não são paralelos e ω_{i−1} × ω_i ≠ 0: com θ = (0,3; −0,6; 1,2) rad e θ̇ = (0,8; −0,5; 1,1) rad/s, no instante inicial, a parte angular de a₂ é ω₁ × ω₂ = (0,382; 0,118; 0) rad/s², horizontal, que existe mesmo sem θ̈. Como h₁ = ẑ, τ₁ é a componente z de T₁."
      en: "Spatial 3R arm (waist about z, shoulder and elbow about horizontal axes). Now the ω_i are not parallel and ω_{i−1} × ω_i ≠ 0: at θ = (0.3, −0.6, 1.2) rad and θ̇ = (0.8, −0.5, 1.1) rad/s, at the first instant, the angular part of a₂ is ω₁ × ω₂ = (0.382, 0.118, 0) rad/s², horizontal, present even without θ̈. Since h₁ = ẑ, τ₁ is the z component of T₁."
    setup: {robot: spatial_3r, q: [0.3, -0.6, 1.2], qd: [0.8, -0.5, 1.1], controller: none, panels: [rnea_steps], play: true}
  - id: cost
    text:
      pt: "Custo. Na pasta Custo, aperte o botão: as operações do Newton–Euler do laboratório dão exatamente 201n − 36 multiplicações e 171n − 42 somas (1.170 / 984 em n = 6), uma reta; as de Lagrange, uma quártica (18.661 / 15.129 em n = 6, 135.086 / 113.478 em n = 12). Compare com a tabela do slide 56 (852 / 738 e 66.271 / 51.548 em n = 6) e com os tempos medidos."
      en: "Cost. In the Cost folder, press the button: the lab's Newton–Euler takes exactly 201n − 36 multiplications and 171n − 42 additions (1,170 / 984 at n = 6), a straight line; Lagrange, a quartic (18,661 / 15,129 at n = 6, 135,086 / 113,478 at n = 12). Compare with slide 56's table (852 / 738 and 66,271 / 51,548 at n = 6) and with the measured times."
    setup: {panels: [cost], play: false}

exercises:
  - id: v3-vertical
    text:
      pt: "Braço planar 3R (l₁ = 0,5 m, l₂ = 0,4 m, l₃ = 0,3 m; z do mundo para cima). Na varredura para frente, calcule a componente vertical v_{3,z} da velocidade da origem O₃ (a junta 3) em θ = ({q1}; {q2}; {q3}) rad, θ̇ = ({qd1}; {qd2}; {qd3}) rad/s."
      en: "Planar 3R arm (l₁ = 0.5 m, l₂ = 0.4 m, l₃ = 0.3 m; world z up). In the forward sweep, compute the vertical component v_{3,z} of the velocity of the origin O₃ (joint 3) at θ = ({q1}, {q2}, {q3}) rad, θ̇ = ({qd1}, {qd2}, {qd3}) rad/s."
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      q3: {min: -1.5, max: 1.5, digits: 2}
      qd1: {min: -2.0, max: 2.0, digits: 2}
      qd2: {min: -2.0, max: 2.0, digits: 2}
      qd3: {min: -2.0, max: 2.0, digits: 2}
    answer:
      quantity: rnea_trace.V
      q: [q1, q2, q3]
      qd: [qd1, qd2, qd3]
      qdd: [0.0, 0.0, 0.0]
      link: 3
      entry: [2]
    unit: "m/s"
    tolerance: {rel: 1.0e-3, abs: 1.0e-4}
    hint:
      pt: "v₁ = 0, v₂ = ω₁ × p₁₂, v₃ = v₂ + ω₂ × p₂₃, com |ω₁| = θ̇₁ e |ω₂| = θ̇₁ + θ̇₂. O elo 1 aponta na direção (cos θ₁, sen θ₁) do plano (x, z). θ₃ e θ̇₃ não entram: O₃ está no eixo da junta 3."
      en: "v₁ = 0, v₂ = ω₁ × p₁₂, v₃ = v₂ + ω₂ × p₂₃, with |ω₁| = θ̇₁ and |ω₂| = θ̇₁ + θ̇₂. Link 1 points along (cos θ₁, sin θ₁) in the (x, z) plane. θ₃ and θ̇₃ do not enter: O₃ is on joint 3's axis."
    solution:
      pt: "v_{3,z} = θ̇₁ l₁ cos θ₁ + (θ̇₁ + θ̇₂) l₂ cos(θ₁ + θ₂) = 0,5 · {qd1} · cos({q1}) + 0,4 · ({qd1} + {qd2}) · cos({q1} + {q2}) = {answer} m/s."
      en: "v_{3,z} = θ̇₁ l₁ cos θ₁ + (θ̇₁ + θ̇₂) l₂ cos(θ₁ + θ₂) = 0.5 · {qd1} · cos({q1}) + 0.4 · ({qd1} + {qd2}) · cos({q1} + {q2}) = {answer} m/s."

  - id: tau3-last-link
    text:
      pt: "Braço planar 3R: o último elo tem m₃ = 0,8 kg, r_{c3} = 0,15 m ao longo do elo e I_{O3} = I^c_{3} + m₃ r_{c3}² = 0,0241667 kg·m² em torno de O₃ (l₁ = 0,5 m, l₂ = 0,4 m, g = 9,81 m/s²). Pela varredura para trás, calcule τ₃ em θ = ({q1}; {q2}; {q3}) rad, θ̇ = ({qd1}; {qd2}; {qd3}) rad/s, θ̈ = ({qdd1}; {qdd2}; {qdd3}) rad/s²."
      en: "Planar 3R arm: the last link has m₃ = 0.8 kg, r_{c3} = 0.15 m along the link and I_{O3} = I^c_{3} + m₃ r_{c3}² = 0.0241667 kg·m² about O₃ (l₁ = 0.5 m, l₂ = 0.4 m, g = 9.81 m/s²). By the backward sweep, compute τ₃ at θ = ({q1}, {q2}, {q3}) rad, θ̇ = ({qd1}, {qd2}, {qd3}) rad/s, θ̈ = ({qdd1}, {qdd2}, {qdd3}) rad/s²."
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      q3: {min: -1.5, max: 1.5, digits: 2}
      qd1: {min: -2.0, max: 2.0, digits: 2}
      qd2: {min: -2.0, max: 2.0, digits: 2}
      qd3: {min: -2.0, max: 2.0, digits: 2}
      qdd1: {min: -3.0, max: 3.0, digits: 2}
      qdd2: {min: -3.0, max: 3.0, digits: 2}
      qdd3: {min: -3.0, max: 3.0, digits: 2}
    answer:
      quantity: rnea
      q: [q1, q2, q3]
      qd: [qd1, qd2, qd3]
      qdd: [qdd1, qdd2, qdd3]
      entry: [2]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-4}
    hint:
      pt: "f₄ = 0, então f₃ = M₃ α₃ + b₃ e τ₃ = h₃ · T₃ = I_{O3} ω̇₃ + m₃ r_{c3} (x₃ × a_{O3}) · h₃ + m₃ g r_{c3} cos(θ₁ + θ₂ + θ₃), com a_{O3} da varredura para frente (tangencial e centrípeta das juntas 1 e 2). No plano, ω₃ × I ω₃ = 0."
      en: "f₄ = 0, so f₃ = M₃ α₃ + b₃ and τ₃ = h₃ · T₃ = I_{O3} ω̇₃ + m₃ r_{c3} (x₃ × a_{O3}) · h₃ + m₃ g r_{c3} cos(θ₁ + θ₂ + θ₃), with a_{O3} from the forward sweep (tangential and centripetal parts from joints 1 and 2). In the plane, ω₃ × I ω₃ = 0."
    solution:
      pt: "τ₃ = 0,0241667 ({qdd1} + {qdd2} + {qdd3}) + 0,12 [0,5 ({qdd1} cos({q2} + {q3}) + {qd1}² sen({q2} + {q3})) + 0,4 (({qdd1} + {qdd2}) cos({q3}) + ({qd1} + {qd2})² sen({q3}))] + 1,1772 cos({q1} + {q2} + {q3}) = {answer} N·m."
      en: "τ₃ = 0.0241667 ({qdd1} + {qdd2} + {qdd3}) + 0.12 [0.5 ({qdd1} cos({q2} + {q3}) + {qd1}² sin({q2} + {q3})) + 0.4 (({qdd1} + {qdd2}) cos({q3}) + ({qd1} + {qd2})² sin({q3}))] + 1.1772 cos({q1} + {q2} + {q3}) = {answer} N·m."

  - id: joint2-horizontal-force
    text:
      pt: "Braço planar 3R (m₂ = 1,2 kg, m₃ = 0,8 kg; l₁ = 0,5 m, l₂ = 0,4 m; centros de massa no meio dos elos, r_{c2} = 0,2 m, r_{c3} = 0,15 m). Com θ̈ = 0, em θ = ({q1}; {q2}; {q3}) rad e θ̇ = ({qd1}; {qd2}; {qd3}) rad/s, qual é a componente horizontal F_{2,x} da força que o elo 1 aplica no elo 2 pela junta 2?"
      en: "Planar 3R arm (m₂ = 1.2 kg, m₃ = 0.8 kg; l₁ = 0.5 m, l₂ = 0.4 m; centres of mass mid-link, r_{c2} = 0.2 m, r_{c3} = 0.15 m). With θ̈ = 0, at θ = ({q1}, {q2}, {q3}) rad and θ̇ = ({qd1}, {qd2}, {qd3}) rad/s, what is the horizontal component F_{2,x} of the force link 1 applies on link 2 through joint 2?"
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      q3: {min: -1.5, max: 1.5, digits: 2}
      qd1: {min: -3.0, max: 3.0, digits: 2}
      qd2: {min: -3.0, max: 3.0, digits: 2}
      qd3: {min: -3.0, max: 3.0, digits: 2}
    answer:
      quantity: rnea_trace.f
      q: [q1, q2, q3]
      qd: [qd1, qd2, qd3]
      qdd: [0.0, 0.0, 0.0]
      link: 2
      entry: [0]
    unit: "N"
    tolerance: {rel: 1.0e-3, abs: 1.0e-4}
    hint:
      pt: "F₂ = F₃ + m₂ a_{c2} + m₂(−g) e F₃ = m₃ a_{c3} + m₃(−g): a parte horizontal é m₂ a_{c2,x} + m₃ a_{c3,x}. Com θ̈ = 0 só sobram as centrípetas: cada ponto gira em torno de cada junta anterior com ω_k = θ̇₁ + … + θ̇_k."
      en: "F₂ = F₃ + m₂ a_{c2} + m₂(−g) and F₃ = m₃ a_{c3} + m₃(−g): the horizontal part is m₂ a_{c2,x} + m₃ a_{c3,x}. With θ̈ = 0 only the centripetal terms remain: each point turns about each earlier joint with ω_k = θ̇₁ + … + θ̇_k."
    solution:
      pt: "F_{2,x} = −(m₂ + m₃) l₁ θ̇₁² cos θ₁ − (m₂ r_{c2} + m₃ l₂)(θ̇₁ + θ̇₂)² cos(θ₁ + θ₂) − m₃ r_{c3} (θ̇₁ + θ̇₂ + θ̇₃)² cos(θ₁ + θ₂ + θ₃) = −1,0 · {qd1}² cos({q1}) − 0,56 ({qd1} + {qd2})² cos({q1} + {q2}) − 0,12 ({qd1} + {qd2} + {qd3})² cos({q1} + {q2} + {q3}) = {answer} N."
      en: "F_{2,x} = −(m₂ + m₃) l₁ θ̇₁² cos θ₁ − (m₂ r_{c2} + m₃ l₂)(θ̇₁ + θ̇₂)² cos(θ₁ + θ₂) − m₃ r_{c3} (θ̇₁ + θ̇₂ + θ̇₃)² cos(θ₁ + θ₂ + θ₃) = −1.0 · {qd1}² cos({q1}) − 0.56 ({qd1} + {qd2})² cos({q1} + {q2}) − 0.12 ({qd1} + {qd2} + {qd3})² cos({q1} + {q2} + {q3}) = {answer} N."

  - id: tau1-pushing
    text:
      pt: "Braço planar 3R parado em θ = ({q1}; {q2}; {q3}) rad, com a ponta empurrando o ambiente com a força vertical F_z = {Fz} N (f_ext = (0; 0; {Fz}; 0; 0; 0), eixos do mundo, z para cima). Que torque τ₁ a junta 1 precisa, com gravidade? (m₁ r_{c1} + (m₂ + m₃) l₁ = 1,375 kg·m, m₂ r_{c2} + m₃ l₂ = 0,56 kg·m, m₃ r_{c3} = 0,12 kg·m; l = (0,5; 0,4; 0,3) m.)"
      en: "Planar 3R arm at rest at θ = ({q1}, {q2}, {q3}) rad, its tip pushing the environment with the vertical force F_z = {Fz} N (f_ext = (0, 0, {Fz}, 0, 0, 0), world axes, z up). What torque τ₁ does joint 1 need, with gravity? (m₁ r_{c1} + (m₂ + m₃) l₁ = 1.375 kg·m, m₂ r_{c2} + m₃ l₂ = 0.56 kg·m, m₃ r_{c3} = 0.12 kg·m; l = (0.5, 0.4, 0.3) m.)"
    params:
      q1: {min: -1.5, max: 1.5, digits: 2}
      q2: {min: -1.5, max: 1.5, digits: 2}
      q3: {min: -1.5, max: 1.5, digits: 2}
      Fz: {min: -20.0, max: 20.0, digits: 1}
    answer:
      quantity: rnea
      q: [q1, q2, q3]
      qd: [0.0, 0.0, 0.0]
      qdd: [0.0, 0.0, 0.0]
      f_ext: [0.0, 0.0, Fz, 0.0, 0.0, 0.0]
      entry: [0]
    unit: "N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-4}
    hint:
      pt: "A varredura para trás começa com f₄ = f_ext, então τ = G(θ) + Jᵀ f_ext. Para a junta 1: G₁ = g Σ (braço horizontal de cada massa) e (Jᵀ f_ext)₁ = F_z vezes a distância horizontal da junta 1 à ponta."
      en: "The backward sweep starts with f₄ = f_ext, so τ = G(θ) + Jᵀ f_ext. For joint 1: G₁ = g Σ (horizontal lever arm of each mass) and (Jᵀ f_ext)₁ = F_z times the horizontal distance from joint 1 to the tip."
    solution:
      pt: "τ₁ = 9,81 [1,375 cos({q1}) + 0,56 cos({q1} + {q2}) + 0,12 cos({q1} + {q2} + {q3})] + {Fz} [0,5 cos({q1}) + 0,4 cos({q1} + {q2}) + 0,3 cos({q1} + {q2} + {q3})] = {answer} N·m."
      en: "τ₁ = 9.81 [1.375 cos({q1}) + 0.56 cos({q1} + {q2}) + 0.12 cos({q1} + {q2} + {q3})] + {Fz} [0.5 cos({q1}) + 0.4 cos({q1} + {q2}) + 0.3 cos({q1} + {q2} + {q3})] = {answer} N·m."

checks:
  - id: rnea-vs-lagrange-3r
    text:
      pt: "Braço planar 3R: Newton–Euler recursivo = M θ̈ + C θ̇ + G montado por Lagrange (C de Christoffel)."
      en: "Planar 3R arm: recursive Newton–Euler = M θ̈ + C θ̇ + G assembled by Lagrange (Christoffel's C)."
    a: {quantity: rnea, q: [0.6, -1.2, 0.9], qd: [0.5, -1.0, 1.5], qdd: [1.0, 0.5, -0.5]}
    b: {quantity: lagrange_tau, q: [0.6, -1.2, 0.9], qd: [0.5, -1.0, 1.5], qdd: [1.0, 0.5, -0.5], form: christoffel}
    tolerance: 1.0e-12
  - id: rnea-vs-lagrange-puma
    text:
      pt: "Puma 560 (6 juntas, com rotores e atrito viscoso): Newton–Euler recursivo = M θ̈ + C θ̇ + F θ̇ + G de Lagrange (τ da ordem de 30 N·m: tolerância 1e-10)."
      en: "Puma 560 (6 joints, with rotors and viscous friction): recursive Newton–Euler = Lagrange's M θ̈ + C θ̇ + F θ̇ + G (τ of order 30 N·m: tolerance 1e-10)."
    a: {quantity: rnea, robot: puma560, q: [0.2, 0.5, -1.0, 0.3, 0.8, -0.4], qd: [0.6, -0.4, 0.9, -1.2, 0.5, 1.5], qdd: [1.0, -0.5, 0.8, 0.3, -1.1, 0.6]}
    b: {quantity: lagrange_tau, robot: puma560, q: [0.2, 0.5, -1.0, 0.3, 0.8, -0.4], qd: [0.6, -0.4, 0.9, -1.2, 0.5, 1.5], qdd: [1.0, -0.5, 0.8, 0.3, -1.1, 0.6], form: slides}
    tolerance: 1.0e-10
  - id: forward-sweep-vs-jacobian
    text:
      pt: "V₃ da varredura para frente (3R) = J₃(θ) θ̇, a velocidade de O₃ pelo jacobiano do elo 3 (aula 5)."
      en: "V₃ of the forward sweep (3R) = J₃(θ) θ̇, the velocity of O₃ by link 3's Jacobian (lesson 5)."
    a: {quantity: rnea_trace.V, q: [0.6, -1.2, 0.9], qd: [0.5, -1.0, 1.5], qdd: [1.0, 0.5, -0.5], link: 3}
    b: {quantity: jacobian_velocity, q: [0.6, -1.2, 0.9], qd: [0.5, -1.0, 1.5], link: 3}
    tolerance: 1.0e-12
  - id: joint1-moment-is-tau1
    text:
      pt: "Braço espacial 3R: a componente z do momento T₁ de f₁ (h₁ = ẑ, a cintura) é o τ₁ que a recursão devolve, τ₁ = H₁ᵀ f₁."
      en: "Spatial 3R arm: the z component of the moment T₁ of f₁ (h₁ = ẑ, the waist) is the τ₁ the recursion returns, τ₁ = H₁ᵀ f₁."
    a: {quantity: rnea_trace.f, robot: spatial_3r, q: [0.3, -0.6, 1.2], qd: [0.8, -0.5, 1.1], qdd: [0.4, 1.0, -0.7], link: 1, entry: [5]}
    b: {quantity: lagrange_tau, robot: spatial_3r, q: [0.3, -0.6, 1.2], qd: [0.8, -0.5, 1.1], qdd: [0.4, 1.0, -0.7], form: christoffel, entry: [0]}
    tolerance: 1.0e-12
  - id: gravity-by-base-acceleration
    text:
      pt: "Puma 560: a recursão com θ̇ = θ̈ = 0 e α₀ = [−g; 0] dá G(θ) = Σ J_ciᵀ(−m_i g), o gradiente da energia potencial (com [g; 0], daria −G)."
      en: "Puma 560: the recursion with θ̇ = θ̈ = 0 and α₀ = [−g; 0] gives G(θ) = Σ J_ciᵀ(−m_i g), the gradient of the potential energy (with [g; 0] it would give −G)."
    a: {quantity: recursion.gravity, robot: puma560, q: [0.2, 0.5, -1.0, 0.3, 0.8, -0.4]}
    b: {quantity: gravity_vector, robot: puma560, q: [0.2, 0.5, -1.0, 0.3, 0.8, -0.4]}
    tolerance: 1.0e-10
  - id: external-wrench
    text:
      pt: "3R parado, sem gravidade, com f₄ = f_ext = (3; 0; −5; 0; 0,4; 0) (N, N·m): o τ da recursão = J(θ)ᵀ f_ext pelo jacobiano montado diretamente."
      en: "3R at rest, no gravity, with f₄ = f_ext = (3, 0, −5, 0, 0.4, 0) (N, N·m): the recursion's τ = J(θ)ᵀ f_ext with the Jacobian built directly."
    a: {quantity: rnea, q: [0.6, -1.2, 0.9], qd: [0.0, 0.0, 0.0], qdd: [0.0, 0.0, 0.0], f_ext: [3.0, 0.0, -5.0, 0.0, 0.4, 0.0], gravity: false}
    b: {quantity: direct.jacobian_transpose_times, q: [0.6, -1.2, 0.9], wrench: [3.0, 0.0, -5.0, 0.0, 0.4, 0.0]}
    tolerance: 1.0e-12
