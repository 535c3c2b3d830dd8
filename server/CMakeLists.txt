# nashgridd: the HTTP daemon
