# Texts of the lessons (app/lessons): why a typed answer could not be read.
# Key: text; {fields} the same as in Portuguese (tests/test_texts.py checks it).
answer_empty: empty answer
answer_long: answer too long
answer_rows: the matrix's rows have different lengths
answer_nan: 'not a number: {text!r}'
answer_none: no number found
answer_size: the answer needs {count} number(s); {given} given
check_progress: 'checking the lessons: {done} of {total} rows, {seconds} s'
