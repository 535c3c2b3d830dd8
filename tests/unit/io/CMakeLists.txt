# core/io: the readers of network files, each against values read off the shared files by hand.
ng_add_unit_test(test_text test_text.c LIBS ng_io)
# MATPOWER and Matgas: the scanner on small texts, the readers on the files of tests/data/networks.
ng_add_unit_test(test_mfile test_mfile.c LIBS ng_io)
