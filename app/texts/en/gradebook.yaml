# The gradebook's CSV header (app/teacher/reports.py). Same keys and fields in pt/gradebook.yaml.
gradebook.number: "Student number"
gradebook.name: "Name"
gradebook.exercise: "Lesson {lesson}: {exercise} (0-1)"
gradebook.lesson: "Lesson {lesson} total (0-{max})"
gradebook.total: "Total (0-{max})"
gradebook.percent: "Total (%)"
