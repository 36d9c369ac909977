"""The `.formulas` file in one home: writing it (writer), reading it back
without evaluating anything (reader), and comparing two versions entry by
entry (compare). Imports emit (the writer's banner and numbers) and below."""
