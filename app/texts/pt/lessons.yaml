# Textos das aulas (app/lessons): por que uma resposta digitada não pôde ser lida.
# Chave: texto; {campos} iguais aos do inglês (tests/test_texts.py confere).
answer_empty: a resposta está vazia
answer_long: a resposta é longa demais
answer_rows: as linhas da matriz têm tamanhos diferentes
answer_nan: 'não é um número: {text!r}'
answer_none: nenhum número encontrado
answer_size: a resposta pede {count} número(s); foram dados {given}
check_progress: 'verificando as aulas: {done} de {total} linhas, {seconds} s'
