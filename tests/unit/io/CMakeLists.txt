# core/io: the readers of network files, each against values read off the shared files by hand.
ng_add_unit_test(test_text test_text.c LIBS ng_io)
