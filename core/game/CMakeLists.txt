# ng_game: the security game on a model, its strategy spaces and the best-response oracles.
add_library(ng_game STATIC game.c enumerate.c oracle.c)
target_link_libraries(ng_game PUBLIC ng_model)
ng_target_defaults(ng_game)
