-- soak.lua: a wrk script for bench/load/soak: a fixed mix of valid requests (matrix games, the
-- city solve, health, examples) and invalid ones (malformed JSON, unknown member, inconsistent
-- sizes, unknown route, wrong method, wrong media type, too large a body), so consecutive
-- requests differ. Each answer is classed by status: 2xx, the 4xx statuses the mix provokes
-- (expected), anything else (unexpected). Prints throughput, latency percentiles and the counts.
local kinds = {}

local function kind(name, weight, method, path, body, ctype, expect)
  kinds[#kinds + 1] = {name = name, weight = weight, method = method, path = path, body = body,
                       ctype = ctype, expect = expect}
end

local city = '{"network":{"example":"city"},"game":{"max_attacked_states":%d,"window_s":5,' ..
             '"connections":1200,"allocation_quantum":100}}'
local json = "application/json"
local max_body = tonumber(os.getenv("NG_SOAK_MAX_BODY") or "16384")

-- Valid: the answer is 200.
kind("matrix", 6, "POST", "/v1/matrix-games/solve", nil, json, 200)
kind("city", 2, "POST", "/v1/solve", nil, json, 200)
kind("healthz", 1, "GET", "/healthz", nil, nil, 200)
kind("examples", 1, "GET", "/v1/examples", nil, nil, 200)
-- Invalid: each provokes one 4xx.
kind("malformed", 1, "POST", "/v1/solve", '{"network": {"example": "city"', json, 400)
kind("unknown_member", 1, "POST", "/v1/matrix-games/solve", '{"payoffs":[[1]],"extra":1}', json,
     400)
kind("ragged_matrix", 1, "POST", "/v1/matrix-games/solve", '{"payoffs":[[1,2],[3]]}', json, 422)
kind("k_too_large", 1, "POST", "/v1/solve", string.format(city, 1000), json, 422)
kind("unknown_route", 1, "GET", "/v1/nothing", nil, nil, 404)
kind("wrong_method", 1, "GET", "/v1/solve", nil, nil, 405)
kind("media_type", 1, "POST", "/v1/solve", "<xml/>", "application/xml", 415)
kind("too_large", 1, "POST", "/v1/matrix-games/solve",
     '{"payoffs":[[' .. string.rep("1,", math.floor(max_body / 2)) .. '1]]}', json, 413)

local expected = {}
for _, k in ipairs(kinds) do expected[k.expect] = true end

-- The request schedule: each kind repeated by its weight, matrices differing from one to the next.
local schedule = {}
local function random_matrix()
  local rows = {}
  for r = 1, 3 do
    local cells = {}
    for c = 1, 3 do cells[c] = string.format("%.3f", math.random() * 10 - 5) end
    rows[r] = "[" .. table.concat(cells, ",") .. "]"
  end
  return '{"payoffs":[' .. table.concat(rows, ",") .. "]}"
end

math.randomseed(20260101)
for round = 1, 32 do
  for _, k in ipairs(kinds) do
    for _ = 1, k.weight do
      local body = k.body
      if k.name == "matrix" then body = random_matrix() end
      if k.name == "city" then body = string.format(city, 1 + (round % 5)) end
      local headers = {}
      if k.ctype then headers["Content-Type"] = k.ctype end
      schedule[#schedule + 1] = wrk.format(k.method, k.path, headers, body)
    end
  end
end

local threads = {}

function setup(thread)
  thread:set("offset", math.random(#schedule))
  threads[#threads + 1] = thread
end

function init(args)
  next_request = offset or 1
  counts = {}
end

function request()
  local r = schedule[next_request]
  next_request = next_request % #schedule + 1
  return r
end

function response(status, headers, body)
  counts[status] = (counts[status] or 0) + 1
end

function done(summary, latency, requests)
  local by_status = {}
  for _, t in ipairs(threads) do
    for status, n in pairs(t:get("counts")) do by_status[status] = (by_status[status] or 0) + n end
  end
  local ok, expected_4xx, unexpected = 0, 0, 0
  local statuses = {}
  for status, n in pairs(by_status) do
    statuses[#statuses + 1] = status
    if status >= 200 and status < 300 then
      ok = ok + n
    elseif expected[status] then
      expected_4xx = expected_4xx + n
    else
      unexpected = unexpected + n
    end
  end
  table.sort(statuses)
  local e = summary.errors
  local socket_errors = e.connect + e.read + e.write + e.timeout
  local s = summary.duration / 1e6
  io.write(string.format("requests      %d in %.2f s\n", summary.requests, s))
  io.write(string.format("requests/s    %.0f\n", summary.requests / s))
  for _, p in ipairs({50, 90, 99, 99.9}) do
    io.write(string.format("latency p%-5s %.2f ms\n", tostring(p), latency:percentile(p) / 1000))
  end
  io.write(string.format("latency max   %.2f ms\n", latency.max / 1000))
  local parts = {}
  for _, status in ipairs(statuses) do
    parts[#parts + 1] = string.format("%d: %d", status, by_status[status])
  end
  io.write("statuses      " .. table.concat(parts, ", ") .. "\n")
  io.write(string.format("answered 2xx  %d\n", ok))
  io.write(string.format("expected 4xx  %d\n", expected_4xx))
  io.write(string.format("unexpected    %d (other statuses %d; socket errors: connect %d, read %d, " ..
                         "write %d, timeout %d)\n", unexpected + socket_errors, unexpected,
                         e.connect, e.read, e.write, e.timeout))
end
