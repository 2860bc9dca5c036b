# O cabeçalho do CSV de notas (app/teacher/reports.py). As mesmas chaves que en/gradebook.yaml.
gradebook.number: "Número"
gradebook.name: "Nome"
gradebook.exercise: "Aula {lesson}: {exercise} (0-1)"
gradebook.lesson: "Aula {lesson} total (0-{max})"
gradebook.total: "Total (0-{max})"
gradebook.percent: "Total (%)"
