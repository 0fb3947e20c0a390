# libho2_tasks: task logic shared by several simulators (goto_targets).
ho2_add_library(tasks OUTPUT ho2_tasks)
