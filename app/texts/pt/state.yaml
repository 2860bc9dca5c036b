# O estado do laboratório e as ações recusando uma entrada (app/lab/state.py, app/lab/actions.py).
engine.lab_not_numbers: "{what} devem ser números; recebido {got}"
engine.lab_gain: "{name} deve ser um número finito ≥ 0; recebido {got}"
engine.lab_not_finite: "{name} devem ser números finitos; recebido {got}"
engine.lab_count: "{name} precisa de {count} valores; recebido {got}"
engine.lab_frequency: "f deve ser ≥ 0 Hz"
engine.lab_dt_range: "Δt deve estar entre {low} e {high} s; recebido {got}"
engine.lab_time_scale_range: "a escala de tempo deve estar entre {low} e {high}; recebido {got}"
engine.lab_model_error_range: "o erro de modelo deve estar entre {low} e {high} %; recebido {got}"
engine.lab_choice: "{what} deve ser um de {choices}; recebido {got}"
engine.lab_unknown_robot: "robô desconhecido '{robot}' (os que há: {names})"
engine.lab_state_length: "{what} precisa de {n} números finitos para {robot}; recebido {got}"
engine.lab_settings_joints: "as configurações são para {count} juntas e {robot} tem {n}"
engine.lab_edits_order: "as edições devem nomear cada elo 0…{last} uma vez, em ordem; recebido {links}"
engine.lab_solid: "elo {link}: sólido desconhecido {solid}"
engine.lab_student_long: "a identificação do estudante passa de {count} caracteres"
engine.lab_state_format: "formato de estado de aba desconhecido {got} (este laboratório lê o formato {format})"
engine.lab_state_object: "um estado de aba deve ser um objeto JSON; recebido {got}"
engine.lab_state_needs: "falta '{key}' no estado de aba"
engine.lab_state_broken: "estado de aba com defeito: {reason}"
engine.lab_state_json: "um estado de aba deve ser JSON: {reason}"
engine.lab_state_type: "{what} deve ser do tipo {kind}; recebido {got}"
engine.lab_unknown_fields: "{what}: campos desconhecidos {fields}"
engine.lab_no_pose: "{robot} não tem a pose '{pose}'"
engine.lab_link_range: "o elo deve ser 0…{last}; recebido {got}"
engine.lab_sizes: "o sólido '{shape}' precisa de {count} medidas; recebido {got}"
engine.lab_tensor_six: "um tensor precisa de 6 valores (I_xx, I_yy, I_zz, I_xy, I_xz, I_yz); recebido {got}"
engine.lab_setup_length: "θ, θ̇ precisam de {n} valores para {robot}"
engine.lab_no_step: "a aula {lesson} não tem o passo '{step}'"
engine.lab_no_exercise: "a aula {lesson} não tem o exercício '{exercise}'"
engine.lab_not_open: "a aula {lesson} não é a que está aberta ({open})"
engine.what.controller: o controlador
engine.what.setpoint: o ponto de ajuste
engine.what.integrator: o integrador
engine.what.fd_method: o método da dinâmica direta
engine.what.drift_correction: a correção da deriva
engine.what.load: a carga
engine.what.c_form: a forma de C
engine.what.language: o idioma
engine.what.shape: a forma
engine.what.feedback: o retorno
engine.what.verdict: o veredito
engine.what.settings: as configurações
engine.what.panels: as opções dos painéis
