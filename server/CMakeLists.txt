# nashgridd: the HTTP daemon, routing by the endpoint table of api/wire.h (shared with the CLI).

# GnuTLS checks the HTTPS certificate and key at start-up and speaks TLS for --healthcheck
# (libmicrohttpd itself serves TLS through it).
pkg_check_modules(GNUTLS REQUIRED IMPORTED_TARGET gnutls)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
# The OpenAPI contract, converted to JSON at build time and embedded (served at /openapi.json).
set(NG_OPENAPI_YAML ${PROJECT_SOURCE_DIR}/openapi/openapi.yaml)
set(NG_OPENAPI_C ${CMAKE_CURRENT_BINARY_DIR}/openapi_json.c)
set(NG_OPENAPI_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/embed_openapi.py ${NG_OPENAPI_YAML})
add_custom_command(
  OUTPUT ${NG_OPENAPI_C}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/embed_openapi.py ${NG_OPENAPI_YAML}
          ${NG_OPENAPI_C} ${PROJECT_VERSION}
  DEPENDS ${NG_OPENAPI_DEPENDS}
  COMMENT "Embedding openapi/openapi.yaml as JSON"
  VERBATIM)

include(${PROJECT_SOURCE_DIR}/web/ui.cmake)

add_executable(
  nashgridd
  main.c
  config.c
  auth.c
  tls.c
  http.c
  body.c
  framing.c
  head.c
  door.c
  flow.c
  send.c
  guard.c
  linger.c
  pool.c
  metrics.c
  log.c
  signals.c
  healthcheck.c
  jobs.c
  jobs_redis.c
  jobview.c
  redis.c
  sse.c
  disconnect.c
  batch.c
  static.c
  cors.c
  ${NG_OPENAPI_C}
  ${NG_UI_C})
target_link_libraries(nashgridd PRIVATE ng_api PkgConfig::MHD PkgConfig::GNUTLS PkgConfig::ZLIB
                                        PkgConfig::HIREDIS Threads::Threads)
target_compile_definitions(nashgridd PRIVATE NG_VERSION="${PROJECT_VERSION}")
ng_target_defaults(nashgridd)
target_include_directories(nashgridd PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
