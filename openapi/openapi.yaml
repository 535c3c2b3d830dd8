openapi: 3.1.0
info:
  title: nashgrid
  version: 0.2.0
  summary: Exact equilibria of the gas-power-water security game.
  description: |
    nashgrid computes exact mixed equilibria of the zero-sum game between an attacker, who alters
    up to K states of an interdependent gas-power-water system to raise the power-generation cost,
    and the operator, who allocates communication connections over the subsystems' attack-detection
    filters (an attack on a state of subsystem i is detected after T / m_i seconds).

    A request gives a network (a descriptor model `E x' = A x + b v`, a component network that the
    service linearises and assembles, the name of an embedded example, or standard network files
    to import: MATPOWER, PSS/E dynamics, Matgas, EPANET and an InfrastructureModels linking
    document) and the game parameters.
    The answer holds both players' mixed strategies, the value (expected cost deviation) and a
    certificate: `lower` is the attacker mixture's payoff against the defender's best response,
    `upper` the defender mixture's payoff against the attacker's best response, both computed by
    exact best-response oracles; `exact` is true only when the relative gap is at most 1e-9.

    Choices where the design is silent:
    - 400 answers malformed JSON and members of the wrong JSON type; 422 answers well-typed values
      that are invalid (out of range, unknown names, inconsistent sizes, singular models).
    - Unknown members are rejected everywhere in requests (422 would hide typos otherwise: 400 with
      the member's pointer).
    - Counts of pure strategies are JSON numbers while they are at most 2^53 and decimal strings
      beyond.
    - Strategies are sorted by decreasing probability, ties in the solver's (deterministic) order,
      so equal requests give equal answers (apart from `solver.elapsed_ms`).
    - Errors are `application/problem+json` (RFC 9457) with an `errors` list of JSON pointers
      (RFC 6901) into the request. Their `type` is `tag:nashgrid,2026:problem/<slug>`, the slug
      one of malformed-request, bad-request (400); unauthorized (401); not-found (404, and 422
      for a name that one imported file gives and the other file lacks); method-not-allowed
      (405); payload-too-large (413); unsupported-media-type (415); invalid-request,
      singular-model, limit-exceeded, unsupported (422); internal-error,
      numerical-failure (500); overloaded (503); deadline-exceeded (504).
    - Limits, each a 422 limit-exceeded naming the field and the remedy: models of at most 8192
      states, and a model whose analysis (estimated before it starts; it cannot be interrupted)
      would outlast the request's time limit, the detail saying how long it would take; a window that needs more than 1e7 time steps for the damage integrals
      (/game/window_s); so many allocation levels (connections / allocation_quantum) that one exact
      defender best response would take over 5e8 operations (/game/connections); a payoff matrix
      over the server's matrix limit for matrix-lp (/solver/method, naming compact-lp).
    - An error in an imported file points at that file's text (`/power/text`) and carries the
      file's 1-based `line` as a member of its errors[] entry (and in its message).
    - With a token configured (see bearerAuth), unknown routes also answer 401, so they reveal
      nothing without it.
    - Request bodies may be compressed (RFC 9110 §8.4): `Content-Encoding: gzip` (or `x-gzip`) or
      `deflate` (the zlib format, RFC 1950, not a raw deflate stream); `identity` or no header
      means the body is sent as it is. The body is decompressed as it streams in and the limit
      (`--max-body`, 8 MiB by default) holds for the bytes sent and for the decompressed bytes:
      once the decompressed size passes it, decoding stops and the answer is 413. A corrupt or
      truncated stream answers 400; any other coding, or more than one, 415 with
      `Accept-Encoding: gzip, deflate`. Answers are never compressed.
    - Deadlines count from the request's arrival (its head received), so reading the body and
      decoding count too: `solver.time_limit_s` for /v1/solve and /v1/matrix-games/solve, the
      server's `--max-time-limit` for every other POST (assemble, import, simulate; sweeps share
      theirs); a deadline passed answers 504. Before the model's analysis (which cannot be
      interrupted) its cost is estimated (about 2 s at 1000 differential states, scaling with their
      cube, plus the sparse reduction of the algebraic states) and a request that cannot fit in the time left answers 422 limit-exceeded at once,
      naming `/solver/time_limit_s` where the request has one, with the estimate and the job
      route that can run it.
    - Answers are bounded, each before it is built (422 limit-exceeded with the pointer of what
      to reduce): /v1/simulate holds at most 1e6 numbers (samples times series: times, cost
      deviation, its absolute value and percentage, each output state), 422 at /samples, /step_s
      or /outputs beyond, and is streamed from its series as it is sent (chunked); the dense E and
      A of /v1/models/assemble at most 2^21 numbers (1024 states), 422 at /matrices beyond (ask
      for `"matrices": "triplets"`); `report.export` of /v1/solve at most 250000 profiles (422 at
      /report/export); /v1/sweeps at most 64 solves;
      /v1/matrix-games/solve a strategy entry per row and column, bounded by the body and the
      matrix limit (a Gambit `.nfg` text declaring more profiles than it can hold is refused, 422
      at /nfg, before its matrix is allocated); /v1/models/import proportional to the files sent;
      batch lines and job results as their endpoints, job results within `--job-store-bytes`.
    - Answers over 64 KiB must be read at `--min-send-rate` (1024 bytes/s) on average once
      `--send-grace` (10 s) has passed, else the connection closes (counted in
      nashgrid_slow_readers_total); the memory of the answers being read is bounded by
      `--answer-memory` (512 MiB): an answer that would pass it is refused 503 with Retry-After.
    - HTTP framing (RFC 9112 §6) is checked before any body is read, and a refusal closes the
      connection: 400 for two Content-Length fields, Content-Length together with
      Transfer-Encoding, `chunked` not the last (or repeated) transfer coding, a transfer coding in
      HTTP/1.0, no Host in HTTP/1.1 or two Host fields; 501 (not-implemented) for a transfer coding
      other than chunked. Absolute-form targets (`GET http://host/healthz`) are served by their
      path; `%00` in a path is not decoded (a name never ends early).
    - An answer given before the body was read (413 by Content-Length, 401, 415, the framing
      refusals) carries `Connection: close`, and the daemon keeps reading and discarding the body
      for up to 2 s and 16 MiB before closing (a lingering close), so a client that sends its whole
      body before reading still receives the answer.
    - Slow clients: a request's head must be in within `--header-timeout` (10 s) of its request
      line, and its body must average `--min-body-rate` (1024 bytes/s) once that time has passed;
      both answer 408 (request-timeout) and close. `--probe-reserve` (8) connections over
      `--max-connections` serve only /healthz and /readyz (503 for anything else), so probes
      answer while clients hold every other connection.
    - Request heads: every status is one problem+json answer, logged and counted. A request line
      other than `METHOD target HTTP/1.x`, a field line without `Name:` (or folded, or with a
      control byte) or a Content-Length other than decimal digits answers 400 (413 past 2^63); a
      target over 8192 bytes 414 (target-too-long); a head over 16384 bytes 431 (head-too-large);
      another HTTP version 505 (http-version-not-supported); a chunked body with a malformed size
      line (1 to 15 hex digits, extensions, CRLF; at most 4096 bytes), data not followed by CRLF,
      or malformed trailers (at most 16384 bytes) 400; each closes the connection. The daemon's
      front door judges every head and follows every body of every connection, on plain HTTP
      and over TLS (which it terminates), so libmicrohttpd never answers one of these itself. On
      a kept-alive or pipelined connection the refusal follows the answers to the requests
      before it. Plain HTTP sent to the HTTPS port is answered 400 in plain text.
    - Signals: SIGTERM, SIGINT and SIGQUIT drain (readiness 503, in-flight requests finish within
      `--shutdown-grace`; a solve still running then is answered 503 and the exit status is 3);
      SIGHUP is ignored; SIGUSR1 logs a status line.
  license:
    name: MIT
    identifier: MIT
servers:
  - url: http://localhost:8080
    description: 'The daemon of scripts/run (port 8080); a client of another daemon sets its own base URL. The daemon also serves this document at /openapi.json.'
security:
  - {}
  - bearerAuth: []
tags:
  - name: games
    description: Solving security games and matrix games.
  - name: models
    description: Importing, assembling and simulating networks.
  - name: jobs
    description: Long work in the background, with progress, events and cancellation.
  - name: operations
    description: Health, readiness, metrics and metadata.
paths:
  /v1/solve:
    post:
      tags: [games]
      operationId: solveGame
      summary: Solve the security game on a network.
      parameters:
        - $ref: '#/components/parameters/ContentEncoding'
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/SolveRequest' }
            examples:
              city:
                summary: The embedded example city, the paper's Sec. V setting.
                value:
                  network: { example: city }
                  game: { max_attacked_states: 5, window_s: 5, connections: 1200, allocation_quantum: 100 }
      responses:
        '200':
          description: A certified equilibrium.
          headers: { X-Request-Id: { $ref: '#/components/headers/X-Request-Id' } }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/SolveResponse' }
            text/csv:
              schema: { type: string, description: 'With `Accept: text/csv` (RFC 9110 negotiation, q values honoured). One row per strategy of either player: `player,probability,states,<one column per subsystem>` (attacker rows: states joined by `;`; defender rows: connections per subsystem).' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '406': { $ref: '#/components/responses/NotAcceptable' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Overloaded' }
        '504': { $ref: '#/components/responses/Timeout' }
  /v1/matrix-games/solve:
    post:
      tags: [games]
      operationId: solveMatrixGame
      summary: Solve a two-player zero-sum matrix game (the row player maximises).
      parameters:
        - $ref: '#/components/parameters/ContentEncoding'
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/MatrixGameRequest' }
            examples:
              simple:
                value: { payoffs: [[2, 0], [0, 1]] }
      responses:
        '200':
          description: The value and both players' optimal mixtures, certified.
          headers: { X-Request-Id: { $ref: '#/components/headers/X-Request-Id' } }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/MatrixGameResponse' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '406': { $ref: '#/components/responses/NotAcceptable' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Overloaded' }
        '504': { $ref: '#/components/responses/Timeout' }
  /v1/models/assemble:
    post:
      tags: [models]
      operationId: assembleModel
      summary: Linearise and assemble a component network into its descriptor model.
      parameters:
        - $ref: '#/components/parameters/ContentEncoding'
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/AssembleRequest' }
      responses:
        '200':
          description: The assembled descriptor model.
          headers: { X-Request-Id: { $ref: '#/components/headers/X-Request-Id' } }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/AssembleResponse' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '406': { $ref: '#/components/responses/NotAcceptable' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Overloaded' }
        '504': { $ref: '#/components/responses/Timeout' }
  /v1/models/import:
    post:
      tags: [models]
      operationId: importModel
      summary: Translate standard network files into a component network and describe its model.
      description: |
        Reads each file given (MATPOWER for power, optionally PSS/E dynamics for its machines,
        Matgas for gas, EPANET for water), translates them into one component network (the
        `components` of a network, docs/modelling.md), applies the interdependencies of the
        linking document and groups each infrastructure into the defender's subsystems. The
        answer lists every quantity the translation derived or defaulted with its rule, the
        readers' warnings, the file record each component came from, the operating point of each
        imported infrastructure and the model's summary. A network over the 8192-state limit still
        imports (`model.solvable` false). The same object, posted as `{"network": {"import":
        {...}}}`, is a network for /v1/solve, /v1/simulate, /v1/sweeps and /v1/models/assemble.
        Network files are large: the body may be sent compressed (Content-Encoding).
      parameters:
        - $ref: '#/components/parameters/ContentEncoding'
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/ImportRequest' }
            examples:
              two-bus:
                summary: A two-bus MATPOWER case (one generator, one load of 50 MW).
                value:
                  power:
                    format: matpower
                    text: |
                      function mpc = two
                      mpc.version = '2';
                      mpc.baseMVA = 100;
                      mpc.bus = [
                        1 3 0 0 0 0 1 1 0 230 1 1.1 0.9;
                        2 1 50 10 0 0 1 1 0 230 1 1.1 0.9;
                      ];
                      mpc.gen = [
                        1 50 0 100 -100 1 100 1 100 0;
                      ];
                      mpc.branch = [
                        1 2 0 0.1 0 100 100 100 0 0 1 -360 360;
                      ];
                  subsystems: { power: { by: one } }
      responses:
        '200':
          description: The translated network, its provenance, operating point and model summary.
          headers: { X-Request-Id: { $ref: '#/components/headers/X-Request-Id' } }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/ImportResponse' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '406': { $ref: '#/components/responses/NotAcceptable' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Overloaded' }
        '504': { $ref: '#/components/responses/Timeout' }
  /v1/simulate:
    post:
      tags: [models]
      operationId: simulateAttack
      summary: Time series of the cost deviation under an attack held over [start_s, end_s] (no detection).
      parameters:
        - $ref: '#/components/parameters/ContentEncoding'
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/SimulateRequest' }
      responses:
        '200':
          description: Sampled time series.
          headers: { X-Request-Id: { $ref: '#/components/headers/X-Request-Id' } }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/SimulateResponse' }
            text/csv:
              schema: { type: string, description: 'With `Accept: text/csv` (RFC 9110 negotiation, q values honoured). One row per sample: `time_s,cost_deviation,cost_deviation_abs[,cost_deviation_percent],<each output state>`.' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '406': { $ref: '#/components/responses/NotAcceptable' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Overloaded' }
        '504': { $ref: '#/components/responses/Timeout' }
  /v1/sweeps:
    post:
      tags: [games]
      operationId: runSweep
      summary: Solve one base request for each value of one varied field (paper Fig. 3).
      parameters:
        - $ref: '#/components/parameters/ContentEncoding'
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/SweepRequest' }
      responses:
        '200':
          description: One solution per value.
          headers: { X-Request-Id: { $ref: '#/components/headers/X-Request-Id' } }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/SweepResponse' }
            text/csv:
              schema: { type: string, description: 'With `Accept: text/csv` (RFC 9110 negotiation, q values honoured). One row per swept value: `value_of_field,value,value_percent,lower,upper,gap,exact,equal_allocation_attacker_equilibrium,equal_allocation_attacker_best_response,defend_power_only,attack_power_only,error`.' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '406': { $ref: '#/components/responses/NotAcceptable' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Overloaded' }
        '504': { $ref: '#/components/responses/Timeout' }
  /v1/examples:
    get:
      tags: [models]
      operationId: listExamples
      summary: The embedded example requests.
      responses:
        '200':
          description: Names and descriptions.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/ExampleList' }
        '401': { $ref: '#/components/responses/Unauthorized' }
  /v1/examples/{name}:
    get:
      tags: [models]
      operationId: getExample
      summary: One embedded example request, ready to post.
      parameters:
        - name: name
          in: path
          required: true
          schema: { type: string }
      responses:
        '200':
          description: The example request.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Example' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
  /v1/jobs:
    post:
      tags: [jobs]
      operationId: submitJob
      summary: Run a solve, sweep, simulation or import in the background, with progress and cancellation.
      description: |
        The request is validated up front as its synchronous endpoint validates it (decoding,
        names, ranges; the work itself is not started), so a bad request answers 400/422 at once
        with its pointers under `/request`. An accepted job answers 202 with `Location:
        /v1/jobs/{id}`; it runs on the same workers as the synchronous endpoints with its own time
        limit (`--max-job-time`, 600 s by default, also the default of `solver.time_limit_s`).
        Finished jobs are kept for `--job-retention` seconds within `--max-jobs` and
        `--job-store-bytes` (the oldest finished jobs go first); a store full of unfinished jobs,
        or a full worker queue, answers 503 with Retry-After. Ids are 128 random bits.

        With a shared store (`--job-store redis://HOST:PORT/DB`) every replica naming it accepts
        jobs into one queue, any replica's free workers take them, and any replica answers for any
        id (GET, DELETE, events, the list); the bounds hold across the replicas, a job whose
        replica dies is run again by another after `--job-claim-timeout` (at most 3 runs), and
        while the store cannot be reached the job routes answer 503 (Retry-After on submissions).
      parameters:
        - $ref: '#/components/parameters/ContentEncoding'
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/JobRequest' }
      responses:
        '202':
          description: Accepted; the job as it is now (usually queued).
          headers:
            X-Request-Id: { $ref: '#/components/headers/X-Request-Id' }
            Location:
              description: '/v1/jobs/{id}'
              schema: { type: string }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Job' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Overloaded' }
    get:
      tags: [jobs]
      operationId: listJobs
      summary: The jobs in the store, newest first, without their results.
      description: |
        With a shared store (`--job-store redis://`) the jobs of every replica, whichever answers.
      parameters:
        - name: limit
          in: query
          required: false
          schema: { type: integer, minimum: 1, maximum: 1000, description: 'Default: 50. Jobs listed, newest first.' }
      responses:
        '200':
          description: At most `limit` jobs, newest first.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/JobList' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/StoreUnreachable' }
  /v1/jobs/{id}:
    parameters:
      - name: id
        in: path
        required: true
        schema: { type: string, pattern: '^[0-9a-f]{32}$' }
    get:
      tags: [jobs]
      operationId: getJob
      summary: A job's status, progress and timestamps, and its result or problem once finished.
      description: |
        With a shared store (`--job-store redis://`) any replica answers for a job submitted to
        any other; its progress is then at most about 0.2 s old.
      responses:
        '200':
          description: The job.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Job' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/StoreUnreachable' }
    delete:
      tags: [jobs]
      operationId: cancelJob
      summary: Cancel a queued or running job.
      description: |
        The job is `cancelled` at once; its work stops at its next deadline check (every 256 grid
        steps of a damage integral, every joint payoff, every fictitious-play round), which frees
        its worker. A GLPK simplex run in progress is not interrupted: it ends at its own time
        limit. With a shared store any replica cancels any job; the replica running it notices
        within about 0.3 s.
      responses:
        '200':
          description: The job, now cancelled.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Job' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '409':
          description: The job has already finished.
          content:
            application/problem+json:
              schema: { $ref: '#/components/schemas/Problem' }
        '503': { $ref: '#/components/responses/StoreUnreachable' }
  /v1/jobs/{id}/events:
    parameters:
      - name: id
        in: path
        required: true
        schema: { type: string, pattern: '^[0-9a-f]{32}$' }
    get:
      tags: [jobs]
      operationId: jobEvents
      summary: A job's progress as Server-Sent Events, ending with its result.
      description: |
        `text/event-stream` (usable with a browser's EventSource; CORS allowed): an
        `event: progress` at once and on every change (at most ten a second), each `data:` the job
        without result; then one `event: result` whose `data:` is the whole finished job
        (succeeded, failed or cancelled), and the stream ends. Each event has an `id:` that grows.
        With a shared store (`--job-store redis://`) any replica streams any job: the replica
        running it publishes each change through Redis, so the events arrive on another replica
        within milliseconds (and every second at the latest if a notification is lost).
      responses:
        '200':
          description: The event stream.
          content:
            text/event-stream:
              schema: { type: string }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/StoreUnreachable' }
  /v1/batch:
    post:
      tags: [jobs]
      operationId: batch
      summary: Many requests in one NDJSON body, their answers streamed back as NDJSON as they finish.
      description: |
        One request a line: `{"id": string | integer, "endpoint": "solve" | "matrix" | "assemble" |
        "simulate" | "sweeps" | "import"` (or `"kind"`, a job kind) `, "request": {...}}`; blank
        lines are skipped. The lines run on `concurrency` workers at once (1 to the number of
        workers, which is the default) with the synchronous limits, and each answer is one line
        `{"id", "line", "status", "result" | "problem"}` (its pointers under `/request`, or into the
        line itself for a line that is not a request), streamed (chunked) in the order they
        finish. A bad line gets its own problem and the others go on. The body is bounded by
        `--max-body` like every body. The answers wait for their client: while 1 MiB of them is
        unread no line is started, and a client that leaves them unread for longer than
        `--send-grace` plus 1 MiB at `--min-send-rate` (10 s + 1024 s by default) has its
        stream cut (the connection closes; `nashgrid_slow_readers_total` counts it).
      parameters:
        - name: concurrency
          in: query
          required: false
          schema: { type: integer, minimum: 1 }
      requestBody:
        required: true
        content:
          application/x-ndjson:
            schema: { type: string }
      responses:
        '200':
          description: One answer line per request line.
          content:
            application/x-ndjson:
              schema: { type: string }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '503': { $ref: '#/components/responses/Overloaded' }
  /healthz:
    get:
      tags: [operations]
      operationId: checkHealth
      summary: Liveness; answered even while solves run.
      security: []
      responses:
        '200':
          description: Alive.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Health' }
  /readyz:
    get:
      tags: [operations]
      operationId: ready
      summary: Readiness; 503 while the daemon drains on shutdown or its shared job store cannot be reached.
      security: []
      responses:
        '200':
          description: Ready.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Health' }
        '503':
          description: Draining, or (with `--job-store redis://`) the job store cannot be reached.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Health' }
  /metrics:
    get:
      tags: [operations]
      operationId: metrics
      summary: Prometheus text exposition (requests by route and status, solve-time histogram, in-flight solves).
      responses:
        '200':
          description: Metrics.
          content:
            text/plain:
              schema: { type: string }
        '401': { $ref: '#/components/responses/Unauthorized' }
  /openapi.json:
    get:
      tags: [operations]
      operationId: openapi
      summary: This document, as JSON.
      responses:
        '200':
          description: The OpenAPI document.
          content:
            application/json:
              schema: { type: object, additionalProperties: true, description: 'An OpenAPI 3.1 document.' }
        '401': { $ref: '#/components/responses/Unauthorized' }
  /version:
    get:
      tags: [operations]
      operationId: getVersion
      summary: Version of the service and of the libraries it uses.
      responses:
        '200':
          description: Versions.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Version' }
        '401': { $ref: '#/components/responses/Unauthorized' }
components:
  parameters:
    ContentEncoding:
      name: Content-Encoding
      in: header
      required: false
      description: The coding of the request body (names in any case), decompressed as it streams in; the body limit holds for the decompressed size too.
      schema:
        type: string
        enum: [gzip, x-gzip, deflate, identity]
  headers:
    X-Request-Id:
      description: The request id the client sent (when it is at most 64 characters of [A-Za-z0-9._-]) or one the service generated.
      schema: { type: string }
  securitySchemes:
    bearerAuth:
      type: http
      scheme: bearer
      description: Only when the daemon is started with a token (--token-file or NASHGRID_TOKEN); /healthz and /readyz stay open.
  responses:
    Unauthorized:
      description: A token is configured and the request has none or a wrong one.
      headers:
        WWW-Authenticate:
          schema: { type: string }
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    BadRequest:
      description: Malformed JSON, a member of the wrong type, an unknown member, a duplicate key; or a compressed body (Content-Encoding gzip or deflate) that is corrupt or truncated.
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    TooLarge:
      description: The body exceeds the configured limit (--max-body, 8 MiB by default), as sent or, for a compressed body, once decompressed.
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    NotAcceptable:
      description: The Accept header allows none of the answer's types (application/json; text/csv too for /v1/solve, /v1/sweeps and /v1/simulate).
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    UnsupportedMediaType:
      description: A Content-Type that is not JSON (application/json, text/plain, form-urlencoded or any +json are taken), or a Content-Encoding other than gzip, deflate or identity, or more than one coding.
      headers:
        Accept-Encoding:
          description: 'The content codings the server accepts (RFC 9110 §15.5.16): `gzip, deflate`; sent when the coding was refused.'
          schema: { type: string }
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    Unprocessable:
      description: Well-formed but invalid (out of range, unknown names, singular model, too large a game for the method).
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    NotFound:
      description: No such route or example.
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    Internal:
      description: A numerical failure the service could not recover from.
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    Overloaded:
      description: All workers busy and the queue full; retry after the Retry-After seconds.
      headers:
        Retry-After:
          schema: { type: integer }
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    StoreUnreachable:
      description: The shared job store (`--job-store redis://`) cannot be reached now; retry later.
      headers:
        Retry-After:
          schema: { type: integer }
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    Timeout:
      description: The deadline passed with no answer at all (an answer with bounds is a 200 marked not exact).
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
  schemas:
    Problem:
      type: object
      description: RFC 9457 problem details.
      required: [type, title, status]
      properties:
        type: { type: string }
        title: { type: string }
        status: { type: integer, minimum: 400, maximum: 599 }
        detail: { type: string }
        errors:
          type: array
          items:
            type: object
            required: [pointer, message]
            properties:
              pointer: { type: string, description: 'JSON pointer (RFC 6901) into the request; empty for the whole body.' }
              message: { type: string }
              line:
                type: integer
                minimum: 1
                description: 'The 1-based line of the file text the pointer names (`/power/text`, `/network/import/gas/text`, ...), when the error is in an imported file.'
    Infrastructure:
      type: string
      enum: [power, gas, water]
    Network:
      description: Exactly one of a descriptor model, a component network, an embedded example or standard files to import (the request of /v1/models/import; its errors point under `/network/import`).
      oneOf:
        - type: object
          required: [descriptor]
          additionalProperties: false
          properties:
            descriptor: { $ref: '#/components/schemas/Descriptor' }
        - type: object
          required: [components]
          additionalProperties: false
          properties:
            components: { $ref: '#/components/schemas/Components' }
        - type: object
          required: [example]
          additionalProperties: false
          properties:
            example: { type: string, examples: [city] }
        - type: object
          required: [import]
          additionalProperties: false
          properties:
            import: { $ref: '#/components/schemas/ImportRequest' }
    Descriptor:
      type: object
      description: |
        The linear descriptor model E x' = A x + b v: E diagonal (a state is differential when
        E_ii != 0, algebraic otherwise), A dense. The algebraic block must be nonsingular
        (index 1; refused when its reciprocal condition number is below 1e-12). Subsystems are the
        distinct subsystem names in order of first appearance.
      required: [states, E, A]
      additionalProperties: false
      properties:
        states:
          type: array
          minItems: 1
          maxItems: 8192
          items:
            type: object
            required: [name, subsystem, infrastructure]
            additionalProperties: false
            properties:
              name: { type: string, minLength: 1, maxLength: 63, description: At most 63 bytes of UTF-8. }
              subsystem: { type: string, minLength: 1, maxLength: 63, description: At most 63 bytes of UTF-8. }
              infrastructure: { $ref: '#/components/schemas/Infrastructure' }
              cost_weight: { type: number, minimum: -1.0e+12, maximum: 1.0e+12, description: 'c_i: cost rate per unit of the state (e.g. $/h per rad); the cost deviation is sum_i c_i x_i. Default: 0.' }
              attackable: { type: boolean, description: 'Default: true for differential states, false for algebraic ones.' }
        E:
          type: array
          description: 'The diagonal of E, one entry per state: s per unit of the equation (1 when the equation is in state units per s).'
          items: { type: number }
        A:
          type: array
          description: 'Rows of A (n x n): A_ij in equation i''s unit per unit of state j (1/s for E = I).'
          items:
            type: array
            items: { type: number }
    Components:
      type: object
      description: |
        A component network, linearised at its operating point (all quantities are deviations)
        and assembled into a descriptor model. State names: `delta.<generator>`,
        `omega.<generator>`, `theta.<bus>`, `head.<gas or water node>`. Differential states:
        generator angles and speeds, gas storage and water tank heads; algebraic: bus angles and
        junction heads. Junction heads may be omitted: the steady state is then solved by damped
        Newton on the nonlinear flow laws. Flows on pipes, compressors and pumps are positive
        from `from` to `to`. A generator's internal node joins its bus with susceptance
        1/reactance; a grid tie adds its susceptance to its bus's diagonal.
      required: [power]
      additionalProperties: false
      properties:
        power:
          type: object
          required: [buses, generators]
          additionalProperties: false
          properties:
            buses:
              type: array
              items:
                type: object
                required: [id, subsystem]
                additionalProperties: false
                properties:
                  id: { type: string }
                  subsystem: { type: string }
            generators:
              type: array
              items:
                type: object
                required: [id, bus, inertia, damping, reactance, cost_angle, cost_speed]
                additionalProperties: false
                properties:
                  id: { type: string }
                  bus: { type: string }
                  inertia: { type: number, exclusiveMinimum: 0, description: 'M = 2 H / omega_s, p.u. s^2/rad (the E entry of omega.<id>).' }
                  damping: { type: number, minimum: 0, description: 'D, p.u. s/rad.' }
                  reactance: { type: number, exclusiveMinimum: 0, description: 'Reactance between the internal node and the bus, p.u. on the system base.' }
                  cost_angle: { type: number, description: 'Cost weight of the angle state delta.<id>: cost rate per rad (e.g. $/h per rad).' }
                  cost_speed: { type: number, description: 'Cost weight of the speed state omega.<id>: cost rate per rad/s.' }
                  gas:
                    type: object
                    description: 'Gas-fired: draws intake * dh at the node, dPm += heat_rate * intake * dh.'
                    required: [node, intake, heat_rate]
                    additionalProperties: false
                    properties:
                      node: { type: string }
                      intake: { type: number, description: 'Fuel flow per unit head deviation at the node, (m^3/s) / Pa.' }
                      heat_rate: { type: number, description: 'Mechanical power per unit fuel flow, p.u. / (m^3/s).' }
                  water:
                    type: object
                    description: 'Cooling water: draws intake * dh at the node, dPm += power_per_flow * intake * dh.'
                    required: [node, intake, power_per_flow]
                    additionalProperties: false
                    properties:
                      node: { type: string }
                      intake: { type: number, description: 'Water flow per unit head deviation, (m^3/s) / m.' }
                      power_per_flow: { type: number, description: 'Mechanical power per unit water flow, p.u. / (m^3/s).' }
            lines:
              type: array
              items:
                type: object
                required: [from, to, susceptance]
                additionalProperties: false
                properties:
                  from: { type: string }
                  to: { type: string }
                  susceptance: { type: number, exclusiveMinimum: 0, description: 'Line susceptance 1/x, p.u.' }
            grid_ties:
              type: array
              items:
                type: object
                required: [bus, susceptance]
                additionalProperties: false
                properties:
                  bus: { type: string }
                  susceptance: { type: number, exclusiveMinimum: 0, description: 'Tie susceptance to the rest of the grid, p.u.' }
        gas:
          type: object
          required: [nodes]
          additionalProperties: false
          properties:
            nodes:
              type: array
              items:
                type: object
                required: [id, kind, subsystem]
                additionalProperties: false
                properties:
                  id: { type: string }
                  kind: { type: string, enum: [source, storage, junction] }
                  head: { type: number, description: 'Gas head (pressure) at the operating point, in the network''s pressure unit (Pa for imported files); required for sources and storages, optional for junctions.' }
                  capacity: { type: number, exclusiveMinimum: 0, description: 'Storage charging ratio R (storages only): gas per pressure unit (m^3/Pa; kg/Pa for imported files).' }
                  subsystem: { type: string }
                  demand: { type: number, description: 'Gas drawn at the node, m^3/s (kg/s for imported files). Default: 0.' }
            pipes:
              type: array
              items:
                type: object
                description: 'Q = sgn C sqrt|h_from^2 - h_to^2|.'
                required: [from, to, coefficient]
                additionalProperties: false
                properties:
                  from: { type: string }
                  to: { type: string }
                  coefficient: { type: number, exclusiveMinimum: 0, description: 'C: flow per pressure unit (m^3/s per Pa).' }
            compressors:
              type: array
              items:
                type: object
                description: 'Q = P / (k2 - k1 r^alpha), r = max(h)/min(h), flow positive from `from` (suction) to `to` (discharge) whatever the heads; k2 - k1 r^alpha must be positive at the operating ratio; an electric load power_per_flow * dQ at its bus, none without a bus (gas-driven).'
                required: [from, to, power, k1, k2, alpha]
                additionalProperties: false
                properties:
                  from: { type: string }
                  to: { type: string }
                  power: { type: number, description: 'P, the compressor''s power demand, p.u.' }
                  k1: { type: number, description: 'Design parameter, p.u. / (m^3/s).' }
                  k2: { type: number, description: 'Design parameter, p.u. / (m^3/s).' }
                  alpha: { type: number, description: 'Exponent of the compression ratio, dimensionless.' }
                  bus: { type: string, description: 'The bus that supplies the compressor; omitted for a gas-driven compressor (no electric load).' }
                  power_per_flow: { type: number, description: 'Electric load per unit flow deviation, p.u. / (m^3/s); default k2 - k1 r0^alpha.' }
        water:
          type: object
          required: [nodes]
          additionalProperties: false
          properties:
            nodes:
              type: array
              items:
                type: object
                required: [id, kind, subsystem]
                additionalProperties: false
                properties:
                  id: { type: string }
                  kind: { type: string, enum: [reservoir, tank, junction] }
                  head: { type: number, description: 'Hydraulic head at the operating point, m.' }
                  capacity: { type: number, exclusiveMinimum: 0, description: 'Tank cross-section, m^2 (tanks only).' }
                  subsystem: { type: string }
                  demand: { type: number, description: 'Water drawn at the node, m^3/s. Default: 0.' }
            pipes:
              type: array
              items:
                type: object
                description: 'Q = sgn C |h_from - h_to|^exponent.'
                required: [from, to, coefficient]
                additionalProperties: false
                properties:
                  from: { type: string }
                  to: { type: string }
                  coefficient: { type: number, exclusiveMinimum: 0, description: 'C, (m^3/s) / m^exponent.' }
                  exponent: { type: number, exclusiveMinimum: 0, description: 'Dimensionless (1/1.85, Hazen-Williams). Default: 0.5405405405405405.' }
            treatment_plants:
              type: array
              items:
                type: object
                description: 'Draws intake * dh at its node; an electric load power_per_flow * intake * dh at its bus.'
                required: [id, node, intake, bus, power_per_flow]
                additionalProperties: false
                properties:
                  id: { type: string }
                  node: { type: string }
                  intake: { type: number, description: 'Water flow per unit head deviation, (m^3/s) / m.' }
                  bus: { type: string }
                  power_per_flow: { type: number, description: 'Electric load per unit water flow, p.u. / (m^3/s).' }
            pumps:
              type: array
              items:
                type: object
                description: |
                  Head gain h_to - h_from = shutoff_head - coefficient * Q^exponent for the flow
                  Q >= 0 from `from` (suction) to `to` (discharge); no flow beyond the shutoff
                  head. With a bus, an electric load power_per_flow * dQ there.
                required: [id, from, to, shutoff_head, coefficient, exponent]
                additionalProperties: false
                properties:
                  id: { type: string }
                  from: { type: string }
                  to: { type: string }
                  shutoff_head: { type: number, exclusiveMinimum: 0, description: 'm' }
                  coefficient: { type: number, exclusiveMinimum: 0, description: 'm / (m^3/s)^exponent' }
                  exponent: { type: number, exclusiveMinimum: 0, description: 'Dimensionless.' }
                  bus: { type: string }
                  power_per_flow: { type: number, minimum: 0, description: 'p.u. / (m^3/s); only with a bus. Default: 0.' }
        nominal_cost:
          type: number
          exclusiveMinimum: 0
          description: 'Nominal power-generation cost rate, in the cost weights'' cost rate (e.g. $/h); lets answers give value_percent_s.'
    Game:
      type: object
      additionalProperties: false
      properties:
        max_attacked_states: { type: integer, minimum: 1, maximum: 64, description: 'K: most states attacked together (at most the attackable states when given). Default: 5.' }
        window_s:
          type: number
          exclusiveMinimum: 0
          maximum: 1.0e+9
          description: 'T: the monitoring window, s. Damages that overflow a double over it (an unstable model over a long window) are a 422 at /game/window_s. Default: 5.'
        connections: { type: integer, minimum: 1, maximum: 1000000, description: 'B: connections per window (a count; the paper''s T M); at least allocation_quantum per subsystem, a multiple of it. Default: 12.' }
        allocation_quantum: { type: integer, minimum: 1, maximum: 1000000, description: 'q: allocations are multiples of q, each at least q. Default: 1.' }
        impact: { type: string, enum: [separable, signed, joint], description: 'Default: separable.' }
        attack_magnitude:
          type: number
          minimum: -1.0e+12
          maximum: 1.0e+12
          not: { const: 0 }
          description: 'v: added to the equation of each attacked state, in that equation''s unit (state unit per s for E = 1); any non-zero value (negative attacks push the other way). Default: 1.'
        attackable_states:
          type: array
          description: 'State names the attacker may target (default: the model''s attackable states).'
          items: { type: string }
        defended_subsystems:
          type: array
          description: 'Subsystems that may receive more than the quantum (default: all).'
          items: { type: string }
    Solver:
      type: object
      additionalProperties: false
      properties:
        method: { type: string, enum: [auto, matrix-lp, compact-lp, fictitious-play], description: 'Default: auto.' }
        tolerance: { type: number, exclusiveMinimum: 0, maximum: 1, description: 'Relative gap at which fictitious play stops (dimensionless). Default: 1.0e-9.' }
        time_limit_s:
          type: number
          exclusiveMinimum: 0
          maximum: 1.0e+9
          description: >-
            Default: 10. Wall-clock limit of the whole request from its arrival, in s, capped by the server's
            maximum: the damage table, the solve, joint payoffs and the baselines all end by it.
            Past it the answer is 504 deadline-exceeded at /solver/time_limit_s, unless fictitious
            play already has bounds (200 with certificate.exact false); default baselines that no
            longer fit are left out. In /v1/sweeps the base's limit (or the server default) bounds
            the whole sweep: each value gets an equal share of the time the earlier values left.
            The model's analysis is not interruptible: it is estimated first (about 2 s at 1000
            differential states, 12 s for 8085 states of which 1515 differential, on a 2-core machine) and refused with a 422 limit-exceeded
            problem at /solver/time_limit_s when it would outlast the time this limit leaves.
        max_iterations: { type: integer, minimum: 1, maximum: 1000000000, description: 'Default: 100000.' }
    SolveRequest:
      type: object
      required: [network]
      additionalProperties: false
      properties:
        network: { $ref: '#/components/schemas/Network' }
        game: { $ref: '#/components/schemas/Game' }
        solver: { $ref: '#/components/schemas/Solver' }
        report:
          type: object
          additionalProperties: false
          properties:
            min_probability:
              type: number
              minimum: 0
              maximum: 1
              description: 'Default: 1e-12. Support entries of either mixture with a probability under this (a probability, no unit) are dropped and the rest renormalised; the certificate is that of the strategies returned. 0 keeps every positive entry; the most probable entry of each mixture is always kept.'
            strategies:
              type: boolean
              description: 'Default: true. For /v1/sweeps: each entry also carries attacker and defender (a solve answer always does).'
            baselines:
              description: true (default) for every cheap baseline, false for none, or a list.
              oneOf:
                - type: boolean
                - type: array
                  items: { type: string, enum: [equal_allocation, defend_power_only, attack_power_only] }
            ranges: { type: boolean, description: 'Default: false. Each attack probability and expected connection over all optimal strategies (separable and signed impacts).' }
            export:
              description: 'The explicit game as Gambit .nfg and CSV (true: both), for games of at most 250000 profiles.'
              oneOf:
                - type: boolean
                - type: array
                  items: { type: string, enum: [nfg, csv] }
    AttackerMixture:
      description: "The attacker's equilibrium mixture (entries under report.min_probability dropped) and each state's probability of being attacked."
      type: object
      required: [strategies, marginals]
      properties:
        strategies:
          type: array
          items:
            type: object
            required: [states, probability]
            properties:
              states: { type: array, items: { type: string } }
              probability: { type: number, minimum: 0, maximum: 1, description: 'A probability (no unit).' }
        marginals:
          type: array
          items:
            type: object
            required: [state, probability]
            properties:
              state: { type: string }
              probability: { type: number, minimum: 0, maximum: 1, description: 'A probability (no unit).' }
    DefenderMixture:
      description: "The defender's equilibrium mixture of allocations (connections per subsystem) and the expected connections of each subsystem."
      type: object
      required: [strategies, expected_connections]
      properties:
        strategies:
          type: array
          items:
            type: object
            required: [allocation, probability]
            properties:
              allocation:
                type: object
                additionalProperties: { type: integer, minimum: 1 }
              probability: { type: number, minimum: 0, maximum: 1, description: 'A probability (no unit).' }
        expected_connections:
          type: array
          items:
            type: object
            required: [subsystem, connections]
            properties:
              subsystem: { type: string }
              connections: { type: number, minimum: 0, description: 'Expected connections of the subsystem (a count).' }
    Baselines:
      description: 'The paper''s comparisons (Sec. VI), each in the unit of value (cost x s): the ones report.baselines asked for.'
      type: object
      properties:
        equal_allocation:
          type: object
          required: [attacker_equilibrium, attacker_best_response, best_response_states]
          properties:
            attacker_equilibrium: { type: number, description: 'Equal allocation (tau = T N / B) against the attacker''s equilibrium mixture, cost x s.' }
            attacker_best_response: { type: number, description: 'Equal allocation against the attacker''s best response, cost x s.' }
            best_response_states: { type: array, items: { type: string } }
        defend_power_only: { $ref: '#/components/schemas/RestrictedValue' }
        attack_power_only: { $ref: '#/components/schemas/RestrictedValue' }
    Certificate:
      type: object
      required: [lower, upper, gap, exact]
      properties:
        lower: { type: number, description: 'The attacker mixture against the defender''s exact best response, cost x s (the unit of value).' }
        upper: { type: number, description: 'The defender mixture against the attacker''s exact best response, cost x s.' }
        gap: { type: number, minimum: 0, description: '(upper - lower) / max(|upper|, |lower|, 1e-6 x the largest payoff): relative, dimensionless.' }
        exact: { type: boolean }
        rational: { type: boolean, description: 'Matrix games with report.rational: the exact answer passed its check in rational arithmetic.' }
    Count:
      description: A number of pure strategies; a decimal string when beyond 2^53.
      oneOf:
        - type: integer
          minimum: 0
        - type: string
          pattern: '^[0-9]+$'
    SolveResponse:
      type: object
      required: [value, certificate, attacker, defender, game, solver, model]
      properties:
        value: { type: number, description: 'Expected damage at equilibrium: the weighted cost deviation integrated over time until detection, in cost x s (the cost weights'' cost rate times seconds, e.g. $/h x s).' }
        value_percent_s: { type: number, description: 'value in percent of the nominal cost rate, times seconds (% x s): 100 value / nominal_cost; a deviation of 1 % of the nominal cost held for 1 s is 1. Only when nominal_cost is known.' }
        value_percent: { type: number, deprecated: true, description: 'The same number as value_percent_s (% x s, not %); kept for 0.1 clients, removed in 0.3.' }
        certificate: { $ref: '#/components/schemas/Certificate' }
        attacker: { $ref: '#/components/schemas/AttackerMixture' }
        defender: { $ref: '#/components/schemas/DefenderMixture' }
        baselines: { $ref: '#/components/schemas/Baselines' }
        game:
          type: object
          required: [attacker_strategies, defender_strategies, targets, subsystems, levels, impact, window_s, connections, allocation_quantum, max_attacked_states]
          properties:
            attacker_strategies: { $ref: '#/components/schemas/Count' }
            defender_strategies: { $ref: '#/components/schemas/Count' }
            targets: { type: integer, minimum: 1, description: Attackable states. }
            subsystems: { type: integer, minimum: 1 }
            levels: { type: integer, minimum: 1, description: 'Allocation levels per subsystem (q, 2q, ...).' }
            impact: { type: string, enum: [separable, signed, joint] }
            window_s: { type: number, description: 's.' }
            connections: { type: integer, description: 'A count.' }
            allocation_quantum: { type: integer, description: 'A count.' }
            max_attacked_states: { type: integer, minimum: 1, description: 'K as solved (the default is cut to the attackable states).' }
        solver: { $ref: '#/components/schemas/SolverReport' }
        model: { $ref: '#/components/schemas/ModelSummary' }
        diagnostics: { $ref: '#/components/schemas/Diagnostics' }
        ranges: { $ref: '#/components/schemas/SecurityRanges' }
        export: { $ref: '#/components/schemas/ExportFiles' }
    RestrictedValue:
      description: Value of a restricted game (paper Sec. V).
      type: object
      required: [value, exact]
      properties:
        value: { type: number, description: 'cost x s, as value.' }
        exact: { type: boolean }
    SolverReport:
      type: object
      required: [method, fallback, iterations, elapsed_ms]
      properties:
        method: { type: string, enum: [matrix-lp, compact-lp, fictitious-play] }
        fallback: { type: boolean }
        fallback_reason: { type: string }
        iterations: { type: integer, minimum: 0 }
        elapsed_ms: { type: number, minimum: 0, description: 'Wall-clock time of the solve, ms.' }
    ModelSummary:
      type: object
      required: [states, differential, algebraic, spectral_abscissa, stable, stability, stability_tolerance]
      properties:
        states: { type: integer, minimum: 1 }
        differential: { type: integer, minimum: 0 }
        algebraic: { type: integer, minimum: 0 }
        spectral_abscissa: { type: [number, 'null'], description: 'Largest real part of the eigenvalues of the reduced model, 1/s; null when the model has no differential state.' }
        stable: { type: boolean, description: 'No mode grows: stability is stable or marginal.' }
        stability: { $ref: '#/components/schemas/StabilityClass' }
        stability_tolerance: { $ref: '#/components/schemas/StabilityTolerance' }
        marginal_modes: { $ref: '#/components/schemas/MarginalModes' }
        stability_note: { type: string, description: 'Only for a marginal model: what its damages mean.' }
    StabilityClass:
      type: string
      enum: [stable, marginal, unstable]
      description: 'stable when the spectral abscissa is below -stability_tolerance, unstable above +stability_tolerance, marginal within (an exact zero eigenvalue, e.g. a grid without a tie, whatever the sign of its rounding; or an undamped oscillation).'
    StabilityTolerance:
      type: number
      minimum: 0
      description: '1/s: 1e-9 times the 1-norm of the reduced matrix F (eigenvalues carry a rounding of about 2.2e-16 ||F||).'
    MarginalModes:
      type: array
      description: 'Only for a marginal model: each mode with |real| <= stability_tolerance (at most 16), its eigenvalue (1/s) and the states its eigenvector moves (entries at least 1e-3 of its largest, algebraic states included). A constant attack on such a state is never restored: it drifts (or oscillates) until detected, and the damage grows with the detection time instead of settling.'
      items:
        type: object
        required: [real, imag, states]
        properties:
          real: { type: number, description: '1/s.' }
          imag: { type: number, minimum: 0, description: 'rad/s; 0 for a real eigenvalue, one entry per conjugate pair.' }
          states: { type: array, items: { type: string } }
    MatrixGameRequest:
      description: Exactly one of payoffs (the row player maximises) and nfg (a two-player zero-sum Gambit strategic-form file, payoff or outcome version).
      oneOf:
        - type: object
          required: [payoffs]
          additionalProperties: false
          properties:
            payoffs:
              type: array
              minItems: 1
              description: 'Rows of the payoff matrix (to the row player), in any one unit.'
              items:
                type: array
                minItems: 1
                items: { $ref: '#/components/schemas/ExactNumber' }
            solver: { $ref: '#/components/schemas/MatrixSolver' }
            report: { $ref: '#/components/schemas/MatrixReport' }
        - type: object
          required: [nfg]
          additionalProperties: false
          properties:
            nfg: { type: string, description: 'The text of a Gambit .nfg file.' }
            solver: { $ref: '#/components/schemas/MatrixSolver' }
            report: { $ref: '#/components/schemas/MatrixReport' }
    MatrixReport:
      type: object
      additionalProperties: false
      properties:
        rational: { type: boolean, description: 'Default: false. Adds the exact answer (reduced fractions) and certificate.rational; payoffs must be integers, exact strings or .nfg numbers; at most 1000000 payoffs.' }
        ranges: { type: boolean, description: 'Default: false. Adds each pure strategy''s min and max probability over all optimal strategies.' }
    MatrixSolver:
      type: object
      additionalProperties: false
      properties:
        time_limit_s: { type: number, exclusiveMinimum: 0, description: 's.' }
    Diagnostics:
      type: object
      description: 'What the assembly of a component network found: each gas and water node''s head and flow imbalance at the operating point, and the steady-state solve of the junction heads left out.'
      required: [imbalances, max_junction_imbalance, steady_state]
      properties:
        imbalances:
          type: array
          items:
            type: object
            required: [node, infrastructure, kind, head, solved, imbalance]
            properties:
              node: { type: string }
              infrastructure: { $ref: '#/components/schemas/Infrastructure' }
              kind: { type: string, enum: [source, storage, junction, reservoir, tank] }
              head: { type: number, description: 'The node''s head at the operating point (the gas pressure unit, or m).' }
              solved: { type: boolean, description: 'The head was solved for (a junction given without one).' }
              imbalance: { type: number, description: 'Inflow minus outflow and demand at the node, in the network''s flow unit (m^3/s).' }
        max_junction_imbalance: { type: number, minimum: 0, description: 'Largest |imbalance| over the junctions, flow unit (m^3/s).' }
        steady_state:
          type: object
          required: [solved_heads, newton_iterations, residual]
          properties:
            solved_heads: { type: integer, minimum: 0 }
            newton_iterations:
              type: object
              required: [gas, water]
              properties:
                gas: { type: integer, minimum: 0 }
                water: { type: integer, minimum: 0 }
            residual: { type: number, minimum: 0, description: 'Final Newton residual, flow unit (m^3/s).' }
    Example:
      description: 'An embedded example: a request ready to post to its endpoint (/v1/examples lists which), or a network ({"components": ...}: post it as {"network": ...}).'
      type: object
      additionalProperties: true
      properties:
        network: { $ref: '#/components/schemas/Network' }
        components: { $ref: '#/components/schemas/Components' }
    FieldValue:
      description: 'A value of the varied field: whatever that field takes (a number for game.connections, a string for game.impact, a list for game.attackable_states).'
      oneOf:
        - type: number
        - type: string
        - type: boolean
        - type: array
          items: { type: string }
        - type: object
          additionalProperties: true
    MatrixGameResponse:
      type: object
      required: [value, row_strategy, column_strategy, certificate, solver]
      properties:
        value: { type: number, description: 'The game value, in the unit of the payoffs.' }
        row_strategy: { type: array, items: { type: number, minimum: 0, maximum: 1 }, description: 'Probabilities (no unit), one per row.' }
        column_strategy: { type: array, items: { type: number, minimum: 0, maximum: 1 }, description: 'Probabilities (no unit), one per column.' }
        row_labels: { type: array, items: { type: string } }
        column_labels: { type: array, items: { type: string } }
        certificate: { $ref: '#/components/schemas/Certificate' }
        solver:
          type: object
          required: [method, iterations, elapsed_ms]
          properties:
            method: { type: string, const: matrix-lp }
            iterations: { type: integer, minimum: 0, description: Simplex iterations. }
            elapsed_ms: { type: number, minimum: 0, description: 'ms.' }
        rational:
          type: object
          description: The exact equilibrium, present only when its check in rational arithmetic passed.
          required: [value, row_strategy, column_strategy, repaired, elapsed_ms]
          properties:
            value: { $ref: '#/components/schemas/Fraction' }
            row_strategy: { type: array, items: { $ref: '#/components/schemas/Fraction' } }
            column_strategy: { type: array, items: { $ref: '#/components/schemas/Fraction' } }
            repaired: { type: boolean, description: 'The float basis failed the exact check and GLPK''s exact simplex repaired it.' }
            elapsed_ms: { type: number, minimum: 0, description: 'ms.' }
        rational_error: { type: string, description: 'Why no exact answer passed the check (certificate.rational is false).' }
        ranges:
          type: object
          required: [row, column, unique, complete]
          properties:
            row: { type: array, items: { $ref: '#/components/schemas/Range' } }
            column: { type: array, items: { $ref: '#/components/schemas/Range' } }
            unique: { type: object, required: [row, column], properties: { row: { type: boolean }, column: { type: boolean } } }
            complete: { type: boolean, description: 'False when the deadline cut the range LPs short: unfinished ranges are the trivial [0, 1].' }
            elapsed_ms: { type: number, minimum: 0, description: 'ms.' }
    ExactNumber:
      description: 'A payoff: a JSON number, or an exact number as a string: an integer, a decimal ("0.125", "1.5e-3") or a fraction ("3/7").'
      oneOf:
        - type: number
        - type: string
          pattern: '^[+-]?([0-9]+/[0-9]+|([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?)$'
    Fraction:
      type: string
      description: A reduced fraction ("-1/5") or an integer ("0", "1").
      pattern: '^-?[0-9]+(/[0-9]+)?$'
    Range:
      type: object
      required: [min, max]
      properties:
        min: { type: number, minimum: 0, maximum: 1, description: 'Smallest probability over all optimal strategies (no unit).' }
        max: { type: number, minimum: 0, maximum: 1, description: 'Largest probability over all optimal strategies (no unit).' }
    SecurityRanges:
      type: object
      description: 'Over all optimal strategies (accurate to about 1e-7; unique when every range is narrower than 1e-6 of its scale).'
      required: [attacker, defender, unique, complete]
      properties:
        attacker:
          type: array
          items: { type: object, required: [state, min, max], properties: { state: { type: string }, min: { type: number, minimum: 0, maximum: 1, description: 'Smallest attack probability (no unit).' }, max: { type: number, minimum: 0, maximum: 1, description: 'Largest attack probability (no unit).' } } }
        defender:
          type: array
          items: { type: object, required: [subsystem, min, max], properties: { subsystem: { type: string }, min: { type: number, description: 'Fewest expected connections (a count).' }, max: { type: number, description: 'Most expected connections (a count).' } } }
        unique: { type: object, required: [attacker, defender], properties: { attacker: { type: boolean }, defender: { type: boolean } } }
        complete: { type: boolean, description: 'False when the deadline cut the LPs short: unfinished ranges are the trivial bounds.' }
        lps: { type: integer, minimum: 0 }
        elapsed_ms: { type: number, minimum: 0, description: 'ms.' }
    ExportFiles:
      type: object
      properties:
        nfg: { type: string, description: 'Gambit strategic form: player 1 the attacker (rows: attack sets), player 2 the defender (allocations).' }
        csv: { type: string, description: 'RFC 4180: a header of allocation labels, one row per attack set.' }
    AssembleRequest:
      type: object
      required: [network]
      additionalProperties: false
      properties:
        network: { $ref: '#/components/schemas/Network' }
        matrices:
          type: string
          enum: [dense, triplets]
          description: >-
            Default: dense. How the answer gives E and A: dense (E a vector, A an array of rows) or triplets (each
            a SparseMatrix of its non-zero entries, so that a model of thousands of states answers
            in the size of its non-zeros).
    AssembleResponse:
      type: object
      required: [states, E, A, subsystems]
      properties:
        states:
          type: array
          items:
            type: object
            required: [name, subsystem, infrastructure, cost_weight, attackable]
            properties:
              name: { type: string }
              subsystem: { type: string }
              infrastructure: { $ref: '#/components/schemas/Infrastructure' }
              cost_weight: { type: number, description: 'Cost rate per unit of the state.' }
              attackable: { type: boolean }
        E:
          description: 'The diagonal of E (as the Descriptor input), or its triplets with matrices: triplets.'
          oneOf:
            - { type: array, items: { type: number } }
            - { $ref: '#/components/schemas/SparseMatrix' }
        A:
          description: 'A by rows (as the Descriptor input), or its triplets with matrices: triplets; entries in the units of the model.'
          oneOf:
            - { type: array, items: { type: array, items: { type: number } } }
            - { $ref: '#/components/schemas/SparseMatrix' }
        subsystems:
          type: array
          items:
            type: object
            required: [name, infrastructure]
            properties:
              name: { type: string }
              infrastructure: { $ref: '#/components/schemas/Infrastructure' }
        model: { $ref: '#/components/schemas/ModelSummary' }
        nominal_cost: { type: number, exclusiveMinimum: 0, description: 'Nominal cost rate (the cost weights'' unit).' }
        diagnostics: { $ref: '#/components/schemas/Diagnostics' }
    SparseMatrix:
      type: object
      description: >-
        The non-zero entries of an n x n matrix in row order (for E, its diagonal: rows equal
        cols); every entry not listed is 0.
      required: [n, rows, cols, values]
      properties:
        n: { type: integer, minimum: 1 }
        rows: { type: array, items: { type: integer, minimum: 0 } }
        cols: { type: array, items: { type: integer, minimum: 0 } }
        values: { type: array, items: { type: number }, description: 'The entries, in the units of E and A.' }
    ImportFile:
      type: object
      description: One network file, its whole text as a JSON string (build it with `jq --rawfile`).
      required: [format, text]
      additionalProperties: false
      properties:
        format: { type: string, description: The file's format; each member of the request takes one. }
        text: { type: string, description: 'The file as it is on disk. An error in it is a 422 at `<file>/text` whose errors[] entry carries its `line`.' }
    ImportRequest:
      type: object
      description: |
        Standard network files and how to translate them. At least one of power, gas and water;
        dynamics only with power. Each file is read whole (its errors carry their line), then
        translated into the component network (docs/modelling.md §2 states every rule with its
        units); the linking document joins the networks; subsystems group each infrastructure.
      additionalProperties: false
      anyOf:
        - required: [power]
        - required: [gas]
        - required: [water]
      dependentRequired:
        dynamics: [power]
      properties:
        power:
          description: 'A MATPOWER case (caseformat version 2): mpc.baseMVA, mpc.bus, mpc.gen, mpc.branch and, when present, mpc.gencost (cost weights at the dispatch point) and mpc.bus_name; other fields are warned about and ignored. Buses of type 4 and generators and branches out of service are left out.'
          allOf:
            - $ref: '#/components/schemas/ImportFile'
            - properties: { format: { const: matpower } }
        dynamics:
          description: 'A PSS/E dynamics data file (.dyr): the GENCLS, GENROU and GENSAL records give H, D and X''d of the generator at their bus (machine id "1" for the first mpc.gen row at that bus, "2" for the second, ...); other records are warned about and skipped; generators without a record take the defaults.'
          allOf:
            - $ref: '#/components/schemas/ImportFile'
            - properties: { format: { const: psse-dyr } }
        gas:
          description: 'A GasModels Matgas case (mgc.junction, mgc.pipe, mgc.compressor, mgc.receipt, mgc.delivery, mgc.storage, ...).'
          allOf:
            - $ref: '#/components/schemas/ImportFile'
            - properties: { format: { const: matgas } }
        water:
          description: 'An EPANET 2.2 input file (.inp), in any of its unit systems; the demands and reservoir heads of the first hydraulic period are used.'
          allOf:
            - $ref: '#/components/schemas/ImportFile'
            - properties: { format: { const: epanet } }
        links: { $ref: '#/components/schemas/LinkingDocument' }
        subsystems:
          type: object
          description: 'How each infrastructure''s states are grouped into subsystems (the defender allocates connections per subsystem).'
          additionalProperties: false
          properties:
            power:
              type: object
              description: 'By MATPOWER bus area (`power-area-<n>`, the default), loss zone (`power-zone-<n>`), `parts` parts of the bus graph with the fewest lines cut (METIS with a fixed seed, `power-part-<k>`), or one subsystem `power`.'
              required: [by]
              additionalProperties: false
              properties:
                by: { type: string, enum: [area, zone, parts, one], description: 'Default: area.' }
                parts: { type: integer, minimum: 1, maximum: 10000, description: 'Required with by parts; at most the number of buses.' }
              if: { properties: { by: { const: parts } } }
              then: { required: [parts], properties: { parts: { type: integer } } }
            gas: { $ref: '#/components/schemas/ImportPartition' }
            water: { $ref: '#/components/schemas/ImportPartition' }
        defaults:
          type: object
          description: 'Values the translation uses where the files give none; each use is listed in the answer''s `derived` with its rule.'
          additionalProperties: false
          properties:
            frequency_hz: { type: number, minimum: 1, maximum: 1000, description: 'System frequency, Hz (omega_s = 2 pi f in M = 2 H / omega_s). Default: 60.' }
            inertia_h_s: { type: number, exclusiveMinimum: 0, maximum: 1000, description: 'Inertia constant H of a machine without dynamics data, s on its MBASE. Default: 5.' }
            damping_pu: { type: number, minimum: 0, maximum: 1000, description: 'Damping D of a machine without dynamics data, pu on its MBASE. Default: 2.' }
            transient_reactance_pu: { type: number, exclusiveMinimum: 0, maximum: 1000, description: 'Transient reactance X''d of a machine without one, pu on its MBASE. Default: 0.3.' }
            pump_efficiency: { type: number, exclusiveMinimum: 0, maximum: 1, description: 'Wire-to-water efficiency of a pump without one. Default: 0.75.' }
    ImportPartition:
      type: object
      description: 'One subsystem named after the infrastructure (the default) or `parts` parts of its node graph with the fewest pipes and compressors cut (METIS with a fixed seed, `<infrastructure>-part-<k>`).'
      required: [by]
      additionalProperties: false
      properties:
        by: { type: string, enum: [parts, one], description: 'Default: one.' }
        parts: { type: integer, minimum: 1, maximum: 10000, description: 'Required with by parts; at most the number of nodes.' }
      if: { properties: { by: { const: parts } } }
      then: { required: [parts], properties: { parts: { type: integer } } }
    LinkingDocument:
      type: object
      description: |
        The InfrastructureModels linking document, as GasPowerModels and PowerWaterModels read
        it: the interdependencies under `it.dep` and nashgrid's own entries under `it.nashgrid`.
        Members beside `it` (other tools' weights and settings, such as `pm_load_priority`) are
        ignored. Each table is an object of named links (at most 100000; names of at most 39
        bytes), and a link's errors point at `/links/it/<table path>/<name>/...`. A link to an id
        that its file lacks is a 422 at the id (`.../gen/id`); a link whose file is not in the
        request is a 422 at the link.
      properties:
        it:
          type: object
          additionalProperties: false
          properties:
            dep:
              type: object
              description: The interdependency tables of GasPowerModels (delivery_gen) and PowerWaterModels (pump_load).
              additionalProperties: false
              properties:
                delivery_gen:
                  type: object
                  description: 'A gas delivery (mgc.delivery id) fuels a generator (mpc.gen row): its withdrawal at the operating point, shared among the generators it fuels by their heat-rate energy, follows the junction pressure, and the generator''s mechanical power follows its fuel.'
                  maxProperties: 100000
                  propertyNames: { maxLength: 39 }
                  additionalProperties:
                    type: object
                    required: [delivery, gen, heat_rate_curve_coefficients]
                    additionalProperties: false
                    properties:
                      delivery: { $ref: '#/components/schemas/LinkRef' }
                      gen: { $ref: '#/components/schemas/LinkRef' }
                      heat_rate_curve_coefficients:
                        type: array
                        minItems: 3
                        maxItems: 3
                        items: { type: number }
                        description: 'The heat-rate curve E(P) = a P^2 + b P + c as [a, b, c]: fuel energy rate in J/s at P in MW. E and dE/dP must be positive at the generator''s PG.'
                      status: { $ref: '#/components/schemas/LinkStatus' }
                pump_load:
                  type: object
                  description: 'A water pump (EPANET pump id) is an electric load (PowerModels load id: the k-th bus of mpc.bus with PD or QD non-zero, in file order).'
                  maxProperties: 100000
                  propertyNames: { maxLength: 39 }
                  additionalProperties:
                    type: object
                    required: [pump, load]
                    additionalProperties: false
                    properties:
                      pump: { $ref: '#/components/schemas/LinkRef' }
                      load: { $ref: '#/components/schemas/LinkRef' }
                      status: { $ref: '#/components/schemas/LinkStatus' }
            nashgrid:
              type: object
              description: nashgrid's own links, in the same document, for couplings the InfrastructureModels tables do not hold.
              additionalProperties: false
              properties:
                synthetic: { type: boolean, description: 'The links are made up, not data of the systems; the answer then warns so. Default: false.' }
                description: { type: string, description: Free text (where the links come from). }
                gen_cooling:
                  type: object
                  description: 'A generator (mpc.gen row) draws cooling water at a water node (EPANET junction or tank), through an orifice (dq/dh = w0 / (2 (h0 - z))), and its output follows the water it gets (PG / w0).'
                  maxProperties: 100000
                  propertyNames: { maxLength: 39 }
                  additionalProperties:
                    type: object
                    required: [gen, node, withdrawal_m3s]
                    additionalProperties: false
                    properties:
                      gen: { $ref: '#/components/schemas/LinkRef' }
                      node: { $ref: '#/components/schemas/LinkRef' }
                      withdrawal_m3s: { type: number, exclusiveMinimum: 0, maximum: 1.0e+6, description: 'Cooling water drawn at the operating point, m^3/s; the node must have a positive pressure head there.' }
                      status: { $ref: '#/components/schemas/LinkStatus' }
                treatment_plant:
                  type: object
                  description: 'A treatment plant at a water node (EPANET junction or tank) is an electric load at a bus (mpc.bus id): an orifice draw at the node and a load in proportion to the water treated (power_mw / withdrawal_m3s).'
                  maxProperties: 100000
                  propertyNames: { maxLength: 39 }
                  additionalProperties:
                    type: object
                    required: [node, bus, withdrawal_m3s, power_mw]
                    additionalProperties: false
                    properties:
                      node: { $ref: '#/components/schemas/LinkRef' }
                      bus: { $ref: '#/components/schemas/LinkRef' }
                      withdrawal_m3s: { type: number, exclusiveMinimum: 0, maximum: 1.0e+6, description: 'Water treated at the operating point, m^3/s.' }
                      power_mw: { type: number, minimum: 0, maximum: 1.0e+6, description: 'Its electric load at the operating point, MW.' }
                      status: { $ref: '#/components/schemas/LinkStatus' }
                compressor_bus:
                  type: object
                  description: 'An electrically driven gas compressor (mgc.compressor id) is a load at a bus (mpc.bus id).'
                  maxProperties: 100000
                  propertyNames: { maxLength: 39 }
                  additionalProperties:
                    type: object
                    required: [compressor, bus]
                    additionalProperties: false
                    properties:
                      compressor: { $ref: '#/components/schemas/LinkRef' }
                      bus: { $ref: '#/components/schemas/LinkRef' }
                      efficiency: { type: number, exclusiveMinimum: 0, maximum: 1, description: 'Drive efficiency; the translation''s default when absent.' }
                      status: { $ref: '#/components/schemas/LinkStatus' }
    LinkRef:
      type: object
      description: 'A component of one file by its own id ({"id": "3"}): an mpc.gen row (1-based), an mpc.bus BUS_I, a PowerModels load number, an mgc table id, an EPANET id. A string of 1 to 39 bytes or an integer.'
      required: [id]
      additionalProperties: false
      properties:
        id:
          oneOf:
            - { type: string, minLength: 1, maxLength: 39 }
            - { type: integer }
    LinkStatus:
      type: integer
      enum: [0, 1]
      description: 1 in service (the default); 0 listed but out of service (the link is not applied).
    ImportResponse:
      type: object
      required: [components, derived, warnings, sources, operating_point, model]
      properties:
        components: { $ref: '#/components/schemas/Components' }
        derived:
          type: array
          description: Every component field the translation derived or defaulted, in the order it was made.
          items:
            type: object
            required: [path, value, rule]
            properties:
              path: { type: string, description: 'JSON pointer into `components` of the field ("/power/generators/0/inertia", "/nominal_cost").', examples: [/power/generators/0/inertia] }
              value: { type: number, description: 'The value, in the unit the rule ends with.' }
              rule: { type: string, description: 'How it was derived, with the inputs, their units and the unit of the value.' }
        warnings:
          type: array
          description: 'What the readers and translators passed over or assumed: at most 1000 in all, the last then saying that further ones were dropped.'
          items:
            type: object
            required: [source, line, message]
            properties:
              source: { type: string, enum: [power, dynamics, gas, water, links], description: The request member the warning is about. }
              line: { type: [integer, 'null'], minimum: 1, description: 'The 1-based line of that file; null for the file as a whole.' }
              message: { type: string }
        sources:
          type: array
          description: 'Where each component came from: one entry per (component, record); a bus with a load also appears as its PowerModels load number, a generator with dynamics data also as its machine record.'
          items:
            type: object
            required: [component, file, table, id, line]
            properties:
              component: { type: string, description: 'JSON pointer into `components` ("/power/buses/0").' }
              file: { type: string, enum: [power, dynamics, gas, water, links] }
              table: { type: string, description: 'The file''s table or record type ("bus", "gen", "branch", "load", "GENROU", "junction", "JUNCTIONS", "treatment_plant").' }
              id: { type: string, description: 'The record''s id in its file (BUS_I, the mpc.gen row, "<bus> ''<machine id>''" of a dynamics record, the link''s name).' }
              line: { type: integer, minimum: 0, description: 'The 1-based line of the record; 0 where the record has no line (a link).' }
        operating_point:
          type: object
          description: The operating point each imported infrastructure is linearised at, by the files' own ids; each member only when that infrastructure is imported.
          properties:
            power:
              type: object
              description: The DC power flow of the case (reference bus at its VA).
              required: [buses, branches]
              properties:
                buses:
                  type: array
                  items:
                    type: object
                    required: [id, angle_rad]
                    properties:
                      id: { type: string, description: BUS_I. }
                      angle_rad: { type: number, description: 'Voltage angle, rad.' }
                branches:
                  type: array
                  description: The branches in service, in file order.
                  items:
                    type: object
                    required: [from, to, flow_mw]
                    properties:
                      from: { type: string, description: F_BUS. }
                      to: { type: string, description: T_BUS. }
                      flow_mw: { type: number, description: 'Active power from `from` to `to`, MW.' }
            gas:
              type: object
              description: The steady state of the gas network.
              required: [junctions, max_residual]
              properties:
                junctions:
                  type: array
                  items:
                    type: object
                    required: [id, pressure_pa]
                    properties:
                      id: { type: string, description: The Matgas junction id. }
                      pressure_pa: { type: number, description: 'Pressure, Pa.' }
                max_residual: { type: number, minimum: 0, description: 'Largest mass imbalance at a junction, kg/s.' }
            water:
              type: object
              description: The steady state of the water network (EPANET's first hydraulic period).
              required: [nodes, links, max_residual]
              properties:
                nodes:
                  type: array
                  items:
                    type: object
                    required: [id, head_m]
                    properties:
                      id: { type: string, description: The EPANET node id. }
                      head_m: { type: number, description: 'Hydraulic head, m.' }
                links:
                  type: array
                  items:
                    type: object
                    required: [id, flow_m3s]
                    properties:
                      id: { type: string, description: The EPANET link id. }
                      flow_m3s: { type: number, description: 'Flow, m^3/s, positive from the link''s first node to its second.' }
                max_residual: { type: number, minimum: 0, description: 'Largest flow imbalance at a node, m^3/s.' }
        model:
          description: The model the network assembles to, when it has at most max_states states; otherwise how many it has.
          oneOf:
            - type: object
              required: [states, differential, algebraic, spectral_abscissa, stable, stability, stability_tolerance, attackable, subsystems, max_states, solvable]
              properties:
                states: { type: integer, minimum: 1 }
                differential: { type: integer, minimum: 0 }
                algebraic: { type: integer, minimum: 0 }
                spectral_abscissa: { type: [number, 'null'], description: 'Largest real part of the eigenvalues of the reduced model, 1/s; null without differential states.' }
                stable: { type: boolean, description: 'No mode grows: stability is stable or marginal.' }
                stability: { $ref: '#/components/schemas/StabilityClass' }
                stability_tolerance: { $ref: '#/components/schemas/StabilityTolerance' }
                marginal_modes: { $ref: '#/components/schemas/MarginalModes' }
                stability_note: { type: string, description: 'Only for a marginal model: what its damages mean.' }
                attackable: { type: integer, minimum: 0, description: States an attacker may alter (the differential ones). }
                subsystems:
                  type: array
                  items:
                    type: object
                    required: [name, infrastructure]
                    properties:
                      name: { type: string }
                      infrastructure: { $ref: '#/components/schemas/Infrastructure' }
                max_states: { type: integer, const: 8192 }
                solvable: { type: boolean, const: true }
            - type: object
              required: [states, max_states, solvable, reason]
              properties:
                states: { type: integer, minimum: 1, description: 'States the network would assemble to (2 per generator, 1 per bus and node): over max_states, or within it with an analysis estimated to outlast the default time limit.' }
                max_states: { type: integer, const: 8192 }
                solvable: { type: boolean, const: false }
                analysis_estimate_s: { type: number, minimum: 0, description: 'The estimated time of the model analysis (seconds), when that is the reason.' }
                reason: { type: string }
        diagnostics: { $ref: '#/components/schemas/Diagnostics' }
    SimulateRequest:
      type: object
      required: [network, attack, horizon_s]
      additionalProperties: false
      properties:
        network: { $ref: '#/components/schemas/Network' }
        attack:
          type: object
          required: [states]
          additionalProperties: false
          properties:
            states: { type: array, minItems: 1, items: { type: string } }
            magnitude: { type: number, minimum: -1.0e+12, maximum: 1.0e+12, description: 'Added to each attacked state''s equation, in its unit (state unit per s for E = 1). Default: 1.' }
            magnitudes: { type: array, description: One per attacked state., items: { type: number, minimum: -1.0e+12, maximum: 1.0e+12 } }
            start_s: { type: number, minimum: 0, maximum: 1.0e+6, description: 's. Default: 0.' }
            end_s: { type: number, minimum: 0, maximum: 1.0e+6, description: 's; default: horizon_s.' }
        horizon_s: { type: number, exclusiveMinimum: 0, maximum: 1.0e+6, description: 's. A response that overflows a double within it is a 422 at /horizon_s.' }
        step_s: { type: number, exclusiveMinimum: 0, maximum: 1.0e+6, description: 's. At most 100000 samples; not with samples.' }
        samples: { type: integer, minimum: 2, maximum: 100000, description: 'Default: 501.' }
        outputs: { type: array, items: { type: string }, description: State names whose series to return. }
    SimulateResponse:
      type: object
      required: [times_s, cost_deviation, cost_deviation_abs, states]
      properties:
        times_s: { type: array, items: { type: number }, description: 's.' }
        cost_deviation: { type: array, items: { type: number }, description: 'sum_i c_i x_i(t), a cost rate (the cost weights'' unit, e.g. $/h).' }
        cost_deviation_abs: { type: array, items: { type: number }, description: 'sum_i c_i |x_i(t)|, a cost rate.' }
        cost_deviation_percent: { type: array, items: { type: number }, description: 'cost_deviation in percent of nominal_cost (%, an instantaneous rate: no time factor).' }
        nominal_cost: { type: number, exclusiveMinimum: 0, description: 'Nominal cost rate (the cost weights'' unit).' }
        states:
          type: array
          items:
            type: object
            required: [name, values]
            properties:
              name: { type: string }
              values: { type: array, items: { type: number }, description: 'The state''s deviation, in its own unit (rad, rad/s, p.u., head unit).' }
    SweepRequest:
      type: object
      required: [base, vary]
      additionalProperties: false
      properties:
        base: { $ref: '#/components/schemas/SolveRequest' }
        vary:
          type: object
          required: [field, values]
          additionalProperties: false
          properties:
            field: { type: string, examples: [game.connections, game.max_attacked_states] }
            values: { type: array, minItems: 1, maxItems: 64, items: { $ref: '#/components/schemas/FieldValue' }, description: 'At most the server''s sweep limit (64 by default).' }
    SweepResponse:
      type: object
      description: |
        One entry per value, in the order of vary.values. The values share the sweep's time limit:
        each gets an equal share of the time the earlier ones left, so time a value does not use
        passes on. A value that runs out of its share is `timed_out` and the sweep goes on with
        the next; the answer is then `complete: false` with the finished entries and a `problem`
        (504) whose errors name each value that did not finish (pointer /vary/values/<i>, message
        "game.max_attacked_states = 4: ..."). Only when no value finished is the answer itself a
        504. A cancelled job's sweep marks the values it did not reach `not_run`.
      required: [field, complete, results]
      properties:
        field: { type: string }
        complete: { type: boolean, description: 'Every value solved.' }
        results:
          type: array
          items:
            type: object
            required: [value_of_field, status]
            properties:
              value_of_field: { $ref: '#/components/schemas/FieldValue' }
              status: { type: string, enum: [solved, timed_out, not_run] }
              detail: { type: string, description: 'timed_out: why.' }
              value: { type: number, description: 'solved: cost x s, as SolveResponse.value.' }
              value_percent_s: { type: number, description: '% x s, as SolveResponse.value_percent_s.' }
              value_percent: { type: number, deprecated: true, description: 'The same number as value_percent_s; removed in 0.3.' }
              certificate: { $ref: '#/components/schemas/Certificate' }
              baselines: { $ref: '#/components/schemas/Baselines' }
              attacker: { $ref: '#/components/schemas/AttackerMixture' }
              defender: { $ref: '#/components/schemas/DefenderMixture' }
        problem:
          allOf: [{ $ref: '#/components/schemas/Problem' }]
          description: 'complete false: the values that did not finish, each an error.'
    ExampleList:
      type: object
      required: [examples]
      properties:
        examples:
          type: array
          items:
            type: object
            required: [name, description]
            properties:
              name: { type: string }
              description: { type: string }
              endpoint: { type: [string, 'null'], description: 'The endpoint the example request is for; null for a network (post it as {"network": {"example": name}}).' }
    JobRequest:
      type: object
      required: [kind, request]
      additionalProperties: false
      properties:
        kind:
          type: string
          enum: [solve, sweep, simulate, import]
          description: 'The endpoint the job runs: /v1/solve, /v1/sweeps, /v1/simulate or /v1/models/import.'
        request: { type: object, description: 'The body that endpoint takes.' }
    JobProgress:
      type: object
      required: [phase, done, total, fraction, eta_s]
      properties:
        phase:
          type: [string, 'null']
          enum: [analysis, damage_table, payoffs, solve, sample, null]
          description: 'The phase running (null while queued). Units of done/total: analysis 0 or 1 of 1; damage_table attacked states finished; payoffs rows of the joint payoff matrix; solve fictitious-play rounds of the round limit (an LP reports nothing until it ends); sample time samples.'
        done: { type: integer, minimum: 0 }
        total: { type: integer, minimum: 1 }
        fraction: { type: number, minimum: 0, maximum: 1, description: 'Of the whole job; never decreases; 1 when it succeeded.' }
        eta_s: { type: [number, 'null'], minimum: 0, description: 'Seconds left in the running phase at its rate so far (for a sweep: the whole sweep at the rate of its values); null while unknown, 0 once finished.' }
        values:
          type: object
          description: 'A sweep: its values finished of all.'
          required: [done, total]
          properties:
            done: { type: integer, minimum: 0 }
            total: { type: integer, minimum: 1 }
    Job:
      type: object
      required: [id, kind, status, href, progress, created_at, started_at, finished_at]
      properties:
        id: { type: string, pattern: '^[0-9a-f]{32}$' }
        kind: { type: string, enum: [solve, sweep, simulate, import] }
        status: { type: string, enum: [queued, running, succeeded, failed, cancelled] }
        href: { type: string, description: '/v1/jobs/{id}' }
        progress: { $ref: '#/components/schemas/JobProgress' }
        created_at: { type: string, format: date-time }
        started_at: { type: [string, 'null'], format: date-time }
        finished_at: { type: [string, 'null'], format: date-time }
        result: { type: object, description: 'succeeded: the answer of the synchronous endpoint (only in GET /v1/jobs/{id} and the result event).' }
        problem:
          allOf: [{ $ref: '#/components/schemas/Problem' }]
          description: 'failed: the problem the synchronous endpoint would answer, pointers under /request (507 when the answer does not fit the store); cancelled: a problem saying so.'
    JobList:
      type: object
      required: [jobs, count, limit]
      properties:
        jobs: { type: array, items: { $ref: '#/components/schemas/Job' } }
        count: { type: integer, minimum: 0, description: 'Jobs in the store.' }
        limit: { type: integer, minimum: 1 }
    Health:
      type: object
      required: [status]
      properties:
        status: { type: string, enum: [ok, ready, draining, job_store_unreachable] }
    Version:
      type: object
      required: [name, version, libmicrohttpd, jansson]
      properties:
        name: { type: string, const: nashgrid }
        version: { type: string }
        libmicrohttpd: { type: string }
        jansson: { type: string }
