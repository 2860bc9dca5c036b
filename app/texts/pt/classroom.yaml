# Avisos da turma (app/classroom.py): a simulação de cada estudante.
# Chave: texto; {campos} iguais aos do inglês (tests/test_texts.py confere).
classroom_diverged: 'A simulação divergiu (valores infinitos ou velocidade absurda): pausada e devolvida
  ao último estado válido.'
classroom_engine_error: 'O motor de dinâmica recusou este passo ({reason}): simulação pausada e devolvida
  ao último estado válido.'
classroom_engine_restarted: O motor de dinâmica parou de responder e foi reiniciado; a simulação continua
  de onde estava.
