id: 15
title: {pt: "Dinâmica no espaço operacional", en: "Operational-space dynamics"}
syllabus: 15
slides: [66, 68]
robot: planar_3r
lab:
  q: [0.6, -1.2, 0.9]
  qd: [0.0, 0.0, 0.0]
  controller: pd_gravity
  gains: {K_p: 30.0, K_d: 6.0}
  gravity: true
  show_ee: true
  force: null
  panels: [operational]
  plots: [theta]

steps:
  - id: ellipsoid-home
    text:
      pt: "Pose inicial θ = (0,6; −1,2; 0,9) rad, com o elipsoide de inércia do efetuador ligado (pasta Cena). κ(J) = 10,25 e as massas efetivas são 1,398 kg e 0,2552 kg: empurrar a mão numa direção custa mais de cinco vezes o que custa na outra. Na pasta do espaço operacional, compare M̄ calculado como J⁻ᵀMJ⁻¹ e como (JM⁻¹Jᵀ)⁻¹."
      en: "Home pose θ = (0.6, −1.2, 0.9) rad, with the end-effector inertia ellipsoid on (Scene folder). κ(J) = 10.25 and the effective masses are 1.398 kg and 0.2552 kg: pushing the hand one way costs more than five times as much as the other way. In the operational-space folder, compare M̄ computed as J⁻ᵀMJ⁻¹ and as (JM⁻¹Jᵀ)⁻¹."
    setup: {q: [0.6, -1.2, 0.9], qd: [0.0, 0.0, 0.0], controller: pd_gravity, gains: {K_p: 30.0, K_d: 6.0}, force: null, show_ee: true, play: false}
  - id: stretched
    text:
      pt: "Braço quase esticado, θ = (0,2; −0,04; −0,04) rad. κ(J) = 301,4 passa do limite de aviso (100), e o elipsoide vira um charuto ao longo do braço: 301,6 kg nessa direção contra 0,241 kg na transversal. Na pose esticada J perde posto e essa massa vai ao infinito; o modelo operacional só vale longe dali."
      en: "Arm almost straight, θ = (0.2, −0.04, −0.04) rad. κ(J) = 301.4 is past the warning level (100), and the ellipsoid turns into a cigar along the arm: 301.6 kg in that direction against 0.241 kg across. At the straight pose J loses rank and that mass goes to infinity; the operational model holds only away from there."
    setup: {q: [0.2, -0.04, -0.04], qd: [0.0, 0.0, 0.0], controller: pd_gravity, gains: {K_p: 30.0, K_d: 6.0}, force: null, show_ee: true, play: false}
  - id: push-home
    text:
      pt: "Empurrão na pose inicial. A força do laboratório é a que a mão exerce sobre o ambiente, então f_ext = (−10; 0; 0) N empurra a mão com f = (10; 0) N no sentido +x. O PD + gravidade começa com τ = G (erro e velocidade nulos), e a aceleração inicial prevista é ẍ = M̄⁻¹f = (10,88; −10,28) m/s², φ̈ = −57,24 rad/s²: a mão não acelera só na direção da força. O painel mostra o mesmo ẍ pelo caminho das juntas, J·θ̈."
      en: "Push at the home pose. The lab's force is the one the hand exerts on the environment, so f_ext = (−10, 0, 0) N pushes the hand with f = (10, 0) N towards +x. PD + gravity starts with τ = G (zero error and velocity), and the predicted initial acceleration is ẍ = M̄⁻¹f = (10.88, −10.28) m/s², φ̈ = −57.24 rad/s²: the hand does not accelerate only along the force. The panel shows the same ẍ by the joint route, J·θ̈."
    setup: {q: [0.6, -1.2, 0.9], qd: [0.0, 0.0, 0.0], controller: pd_gravity, gains: {K_p: 30.0, K_d: 6.0}, force: [-10.0, 0.0, 0.0], show_ee: true, play: true}
  - id: push-near-singular
    text:
      pt: "O mesmo empurrão de 10 N em +x com o braço quase esticado: ẍ_x = 0,565 m/s² só. Troque a força para f_ext = (0; 0; −10) N (a mão empurrada 10 N para cima, +z): ẍ_z = 40,97 m/s². Ao longo do braço a mão é pesada; na transversal, leve."
      en: "The same 10 N push towards +x with the arm almost straight: ẍ_x = 0.565 m/s² only. Change the force to f_ext = (0, 0, −10) N (the hand pushed 10 N upwards, +z): ẍ_z = 40.97 m/s². Along the arm the hand is heavy; across it, light."
    setup: {q: [0.2, -0.04, -0.04], qd: [0.0, 0.0, 0.0], controller: pd_gravity, gains: {K_p: 30.0, K_d: 6.0}, force: [-10.0, 0.0, 0.0], show_ee: true, play: true}
  - id: free-fall
    text:
      pt: "Sem controlador (τ = 0), aperte play: o braço cai a partir da pose quase esticada. Enquanto ele dobra, κ(J) cai, o aviso some e o elipsoide encolhe e gira; com o braço em movimento, C̄ẋ = J⁻ᵀCθ̇ − M̄J̇θ̇ deixa de ser zero no painel."
      en: "With no controller (τ = 0), press play: the arm falls from the almost straight pose. As it folds, κ(J) drops, the warning goes away and the ellipsoid shrinks and turns; with the arm moving, C̄ẋ = J⁻ᵀCθ̇ − M̄J̇θ̇ is no longer zero in the panel."
    setup: {q: [0.2, -0.04, -0.04], qd: [0.0, 0.0, 0.0], controller: none, force: null, gravity: true, show_ee: true, play: false}
  - id: puma-elbow
    text:
      pt: "Puma 560, tarefa completa (posição e orientação, 6 coordenadas). O passo abre na pose nominal (0; π/4; −π; 0; π/4; 0) rad, onde κ(J) = 7,884. Digite nas juntas θ = (0; 0,5; −1,5; 0; 0,8; 0) rad: o cotovelo fica quase esticado, κ(J) = 460,1, e o elipsoide se alonga na direção radial (o braço não consegue estender mais a mão). As três últimas coordenadas são as de ω (jacobiano geométrico), e o atrito das juntas acrescenta J⁻ᵀFθ̇."
      en: "Puma 560, full task (position and orientation, 6 coordinates). The step opens at the nominal pose (0, π/4, −π, 0, π/4, 0) rad, where κ(J) = 7.884. Type θ = (0, 0.5, −1.5, 0, 0.8, 0) rad into the joints: the elbow is then almost straight, κ(J) = 460.1, and the ellipsoid stretches radially (the arm cannot reach further out). The last three coordinates are those of ω (geometric Jacobian), and the joints' friction adds J⁻ᵀFθ̇."
    setup: {robot: puma560, controller: pd_gravity, force: null, show_ee: true, play: false}

exercises:
  - id: mbar-entry
    text:
      pt: "Braço planar 3R do laboratório (l = 0,5; 0,4; 0,3 m; m = 1,5; 1,2; 0,8 kg), tarefa x = (x, z, φ). Calcule a entrada M̄₁₁ da matriz de massa operacional em θ = ({q1}; {q2}; {q3}) rad."
      en: "The lab's planar 3R arm (l = 0.5, 0.4, 0.3 m; m = 1.5, 1.2, 0.8 kg), task x = (x, z, φ). Compute the entry M̄₁₁ of the operational mass matrix at θ = ({q1}, {q2}, {q3}) rad."
    params:
      q1: {min: -0.5, max: 1.0, digits: 2}
      q2: {min: -2.0, max: -0.6, digits: 2}
      q3: {min: -1.0, max: 1.0, digits: 2}
    answer:
      quantity: operational.mass_matrix
      q: [q1, q2, q3]
      task: planar
      entry: [0, 0]
    unit: "kg"
    tolerance: {rel: 1.0e-3, abs: 1.0e-4}
    hint:
      pt: "M̄ = J⁻ᵀ M J⁻¹ = (J M⁻¹ Jᵀ)⁻¹, com J a matriz 3×3 das linhas x, z e φ (a última é (1, 1, 1)). M̄₁₁ é a força em x que dá ẍ = 1 m/s² segurando z e φ parados."
      en: "M̄ = J⁻ᵀ M J⁻¹ = (J M⁻¹ Jᵀ)⁻¹, with J the 3×3 matrix of the rows x, z and φ (the last one is (1, 1, 1)). M̄₁₁ is the force along x that gives ẍ = 1 m/s² while holding z and φ still."
    solution:
      pt: "Monte J e M em θ = ({q1}; {q2}; {q3}) rad, calcule JM⁻¹Jᵀ, inverta e leia a entrada (1,1): M̄₁₁ = {answer} kg."
      en: "Build J and M at θ = ({q1}, {q2}, {q3}) rad, compute JM⁻¹Jᵀ, invert it and read the (1,1) entry: M̄₁₁ = {answer} kg."

  - id: task-force
    text:
      pt: "Na pose inicial θ = (0,6; −1,2; 0,9) rad do braço 3R, os motores aplicam τ = ({tau1}; {tau2}; {tau3}) N·m. Calcule a força generalizada equivalente no efetuador, f = (f_x; f_z; τ_φ)."
      en: "At the 3R arm's home pose θ = (0.6, −1.2, 0.9) rad, the motors apply τ = ({tau1}, {tau2}, {tau3}) N·m. Compute the equivalent generalised force at the end effector, f = (f_x, f_z, τ_φ)."
    params:
      tau1: {min: -10.0, max: 10.0, digits: 2}
      tau2: {min: -5.0, max: 5.0, digits: 2}
      tau3: {min: -2.0, max: 2.0, digits: 2}
    answer:
      quantity: operational.force
      q: [0.6, -1.2, 0.9]
      tau: [tau1, tau2, tau3]
      task: planar
    unit: "N, N, N·m"
    tolerance: {rel: 1.0e-3, abs: 1.0e-4}
    hint:
      pt: "f = J⁻ᵀτ: resolva Jᵀ f = τ. Nesta pose J = [[−0,14512; 0,137201; −0,088656], [1,029403; 0,616735; 0,286601], [1; 1; 1]]."
      en: "f = J⁻ᵀτ: solve Jᵀ f = τ. At this pose J = [[−0.14512, 0.137201, −0.088656], [1.029403, 0.616735, 0.286601], [1, 1, 1]]."
    solution:
      pt: "Resolvendo Jᵀ f = ({tau1}; {tau2}; {tau3}) N·m: f = {answer} (N, N, N·m)."
      en: "Solving Jᵀ f = ({tau1}, {tau2}, {tau3}) N·m: f = {answer} (N, N, N·m)."

  - id: condition
    text:
      pt: "Calcule o número de condição κ(J) = σ_max/σ_min do jacobiano da tarefa (x, z, φ) do braço 3R em θ = ({q1}; {q2}; {q3}) rad (comprimentos em metros)."
      en: "Compute the condition number κ(J) = σ_max/σ_min of the 3R arm's task Jacobian (x, z, φ) at θ = ({q1}, {q2}, {q3}) rad (lengths in metres)."
    params:
      q1: {min: -0.5, max: 1.0, digits: 2}
      q2: {min: -1.5, max: -0.1, digits: 2}
      q3: {min: -1.0, max: 1.0, digits: 2}
    answer:
      quantity: operational.condition
      q: [q1, q2, q3]
      task: planar
    unit: "—"
    tolerance: {rel: 1.0e-3, abs: 1.0e-3}
    hint:
      pt: "σ são os valores singulares de J (raízes dos autovalores de JᵀJ). det J = l₁l₂ sen θ₂: quanto menor |θ₂|, maior κ."
      en: "σ are the singular values of J (square roots of the eigenvalues of JᵀJ). det J = l₁l₂ sin θ₂: the smaller |θ₂|, the larger κ."
    solution:
      pt: "Com os valores singulares de J em θ = ({q1}; {q2}; {q3}) rad: κ(J) = {answer}."
      en: "With the singular values of J at θ = ({q1}, {q2}, {q3}) rad: κ(J) = {answer}."

  - id: push-acceleration
    text:
      pt: "O braço 3R está parado na pose inicial θ = (0,6; −1,2; 0,9) rad, com a gravidade compensada (τ = G + Jᵀf). Empurra-se a mão com f = ({fx}; {fz}; 0) (N, N, N·m). Calcule a aceleração inicial ẍ = (ẍ; z̈; φ̈)."
      en: "The 3R arm is at rest at the home pose θ = (0.6, −1.2, 0.9) rad, with gravity compensated (τ = G + Jᵀf). The hand is pushed with f = ({fx}, {fz}, 0) (N, N, N·m). Compute the initial acceleration ẍ = (ẍ, z̈, φ̈)."
    params:
      fx: {min: -10.0, max: 10.0, digits: 1}
      fz: {min: -10.0, max: 10.0, digits: 1}
    answer:
      quantity: operational.push
      q: [0.6, -1.2, 0.9]
      force: [fx, fz, 0.0]
      task: planar
    unit: "m/s², m/s², rad/s²"
    tolerance: {rel: 1.0e-3, abs: 1.0e-3}
    hint:
      pt: "Em repouso J̇θ̇ = 0 e C̄ẋ = 0, e Ḡ é cancelado pela compensação: M̄ẍ = f, ẍ = M̄⁻¹f = JM⁻¹Jᵀf. Nesta pose M̄ = [[2,10793; −0,697228; 0,351245], [−0,697228; 1,731342; −0,443377], [0,351245; −0,443377; 0,146379]]."
      en: "At rest J̇θ̇ = 0 and C̄ẋ = 0, and Ḡ is cancelled by the compensation: M̄ẍ = f, ẍ = M̄⁻¹f = JM⁻¹Jᵀf. At this pose M̄ = [[2.10793, −0.697228, 0.351245], [−0.697228, 1.731342, −0.443377], [0.351245, −0.443377, 0.146379]]."
    solution:
      pt: "ẍ = M̄⁻¹ ({fx}; {fz}; 0) = {answer} (m/s², m/s², rad/s²)."
      en: "ẍ = M̄⁻¹ ({fx}, {fz}, 0) = {answer} (m/s², m/s², rad/s²)."

checks:
  - id: effective-masses-two-routes
    text:
      pt: "As massas efetivas do elipsoide na pose inicial (1,398 kg e 0,2552 kg), 1/μ_i com μ_i os autovalores de J_v M⁻¹ J_vᵀ, saem iguais do bloco linear de M̄⁻¹ com M̄ = J⁻ᵀMJ⁻¹ (sem inverter M)."
      en: "The ellipsoid's effective masses at the home pose (1.398 kg and 0.2552 kg), 1/μ_i with μ_i the eigenvalues of J_v M⁻¹ J_vᵀ, come out the same from the linear block of M̄⁻¹ with M̄ = J⁻ᵀMJ⁻¹ (no inverse of M)."
    a: {quantity: operational.effective_masses, q: [0.6, -1.2, 0.9], task: planar}
    b: {quantity: operational.effective_masses_inverse_route, q: [0.6, -1.2, 0.9], task: planar}
    tolerance: 1.0e-10
  - id: mbar-two-routes
    text:
      pt: "M̄ pelos dois caminhos na pose inicial do 3R: J⁻ᵀMJ⁻¹ = (JM⁻¹Jᵀ)⁻¹."
      en: "M̄ by both routes at the 3R's home pose: J⁻ᵀMJ⁻¹ = (JM⁻¹Jᵀ)⁻¹."
    a: {quantity: operational.mass_matrix, q: [0.6, -1.2, 0.9], task: planar}
    b: {quantity: operational.mass_matrix_inverse_route, q: [0.6, -1.2, 0.9], task: planar}
    tolerance: 1.0e-12
  - id: mbar-two-routes-puma
    text:
      pt: "O mesmo para o Puma 560 na pose nominal, tarefa completa (6 × 6)."
      en: "The same for the Puma 560 at the nominal pose, full task (6 × 6)."
    a: {quantity: operational.mass_matrix, robot: puma560, q: [0.0, 0.7853981633974483, -3.141592653589793, 0.0, 0.7853981633974483, 0.0], task: full}
    b: {quantity: operational.mass_matrix_inverse_route, robot: puma560, q: [0.0, 0.7853981633974483, -3.141592653589793, 0.0, 0.7853981633974483, 0.0], task: full}
    tolerance: 1.0e-11
  - id: coriolis-two-routes
    text:
      pt: "C̄ẋ como no slide 67, M̄JM⁻¹Cθ̇ − M̄J̇θ̇ (J̇θ̇ analítico), = J⁻ᵀCθ̇ − M̄J̇θ̇ com J̇θ̇ por diferenças finitas, em θ̇ = (0,5; −1,0; 1,5) rad/s (tolerância de diferença finita)."
      en: "C̄ẋ as on slide 67, M̄JM⁻¹Cθ̇ − M̄J̇θ̇ (analytical J̇θ̇), = J⁻ᵀCθ̇ − M̄J̇θ̇ with J̇θ̇ by finite differences, at θ̇ = (0.5, −1.0, 1.5) rad/s (finite-difference tolerance)."
    a: {quantity: operational.coriolis, q: [0.6, -1.2, 0.9], qd: [0.5, -1.0, 1.5], task: planar}
    b: {quantity: operational.coriolis_fd, q: [0.6, -1.2, 0.9], qd: [0.5, -1.0, 1.5], task: planar}
    tolerance: 1.0e-8
  - id: push-two-routes
    text:
      pt: "Empurrão de 10 N em +x perto da singularidade, θ = (0,2; −0,04; −0,04) rad (κ = 301,4): ẍ = M̄⁻¹f no espaço da tarefa = J·ABA(θ, 0, G + Jᵀf) pelas juntas."
      en: "A 10 N push towards +x near the singularity, θ = (0.2, −0.04, −0.04) rad (κ = 301.4): ẍ = M̄⁻¹f in task space = J·ABA(θ, 0, G + Jᵀf) through the joints."
    a: {quantity: operational.push, q: [0.2, -0.04, -0.04], force: [10.0, 0.0, 0.0], task: planar}
    b: {quantity: joint_space.push, q: [0.2, -0.04, -0.04], force: [10.0, 0.0, 0.0], task: planar}
    tolerance: 1.0e-10
  - id: push-two-routes-puma
    text:
      pt: "O empurrão no Puma 560 (pose nominal, 10 N em x): os dois caminhos dão o mesmo (a; ω̇)."
      en: "The push on the Puma 560 (nominal pose, 10 N along x): both routes give the same (a, ω̇)."
    a: {quantity: operational.push, robot: puma560, q: [0.0, 0.7853981633974483, -3.141592653589793, 0.0, 0.7853981633974483, 0.0], force: [10.0, 0.0, 0.0, 0.0, 0.0, 0.0], task: full}
    b: {quantity: joint_space.push, robot: puma560, q: [0.0, 0.7853981633974483, -3.141592653589793, 0.0, 0.7853981633974483, 0.0], force: [10.0, 0.0, 0.0, 0.0, 0.0, 0.0], task: full}
    tolerance: 1.0e-10
  - id: gravity-two-routes
    text:
      pt: "Ḡ = J⁻ᵀG na pose inicial = f = J⁻ᵀτ aplicado a τ = G(θ) = (16,791431624679397; 5,658685849066472; 1,1246221149986626) N·m: a força no efetuador que equivale ao peso do braço."
      en: "Ḡ = J⁻ᵀG at the home pose = f = J⁻ᵀτ applied to τ = G(θ) = (16.791431624679397, 5.658685849066472, 1.1246221149986626) N·m: the end-effector force equivalent to the arm's weight."
    a: {quantity: operational.gravity, q: [0.6, -1.2, 0.9], task: planar}
    b: {quantity: operational.force, q: [0.6, -1.2, 0.9], tau: [16.791431624679397, 5.658685849066472, 1.1246221149986626], task: planar}
    tolerance: 1.0e-12
  - id: statics-round-trip
    text:
      pt: "Ida e volta da estática: f = J⁻ᵀτ para τ = (2; 1; 0,5) N·m dá f = (−0,66413707…; 1,96889601…; −0,12316723…); a recursão com essa força na mão (slide 61, uso 3: Jᵀf) devolve τ. No mundo, a tarefa (x, z, φ) é a chave [f_x; 0; f_z; 0; −τ_φ; 0], porque φ gira em torno de −y."
      en: "Statics round trip: f = J⁻ᵀτ for τ = (2, 1, 0.5) N·m gives f = (−0.66413707…, 1.96889601…, −0.12316723…); the recursion with that force at the hand (slide 61, use 3: Jᵀf) returns τ. In world axes the task (x, z, φ) is the wrench [f_x; 0; f_z; 0; −τ_φ; 0], because φ turns about −y."
    a: {quantity: recursion.jacobian_transpose_times, q: [0.6, -1.2, 0.9], wrench: [-0.6641370737578983, 0.0, 1.9688960110825142, 0.0, 0.12316723839081108, 0.0]}
    b: {value: [2.0, 1.0, 0.5]}
    tolerance: 1.0e-12
