// hydraulics.mjs: the reference hydraulics of an EPANET input file at time 0, computed by the
// EPANET 2.2 toolkit itself (the v2.2 engine of the npm package epanet-js, compiled from
// OWA-EPANET): open, openH, initH, runH for the first period only, then every node's head,
// pressure and demand and every link's flow and status, as JSON on stdout.
//
// Usage: node hydraulics.mjs [--modules DIR] NET.inp
//        node hydraulics.mjs [--modules DIR] --check NET.inp FIXTURE.json
// DIR holds the node_modules folder where epanet-js is installed (default: the current
// directory). --check recomputes and compares with FIXTURE.json: strings equal, numbers within
// 1e-9 relative; exit 1 on the first difference.
//
// SI values use EPANET's own constants (types.h), as core/io/epanet.h does: heads and elevations
// in ft times 0.3048 (SI files: m as EPANET reports them); flows in the file's units divided by
// the units per cfs, times 0.028317 m^3 per ft^3. pressure_head_m is head_m - elevation_m (EPANET
// reports pressure as that difference times its pressure-unit factor); pressure is EPANET's value
// in the file's pressure units (psi for US flow units).
import fs from "node:fs";
import path from "node:path";
import { createRequire } from "node:module";

const M_PER_FT = 0.3048;
const M3_PER_FT3 = 0.028317;
const FLOW_UNITS = ["CFS", "GPM", "MGD", "IMGD", "AFD", "LPS", "LPM", "MLD", "CMH", "CMD"];
const PER_CFS = [1.0, 448.831, 0.64632, 0.5382, 1.9837, 28.317, 1699.0, 2.4466, 101.94, 2446.6];
const NODE_TYPES = ["junction", "reservoir", "tank"];
const LINK_TYPES = ["cv", "pipe", "pump", "prv", "psv", "pbv", "fcv", "tcv", "gpv"];

function usage() {
  console.error("usage: node hydraulics.mjs [--modules DIR] [--check] NET.inp [FIXTURE.json]");
  process.exit(2);
}

async function loadToolkit(modulesDir) {
  const require = createRequire(path.resolve(modulesDir, "package.json"));
  const epanet = require("epanet-js");
  const { Workspace } = require("epanet-js/slim");
  const enginePath = require.resolve("epanet-js/engines/v2.2");
  const { EpanetEngine } = require(enginePath);
  // In Node the engine cannot fetch its .wasm by URL: hand it the bytes.
  const wasmBinary = fs.readFileSync(path.join(path.dirname(enginePath), "EpanetEngine.wasm"));
  const ws = new Workspace();
  await ws.loadModuleVersion(() => EpanetEngine({ wasmBinary }));
  const pkg = JSON.parse(
    fs.readFileSync(
      path.join(path.dirname(require.resolve("epanet-js")), "..", "package.json"),
      "utf8",
    ),
  );
  return { epanet, ws, version: pkg.version };
}

function solve(toolkit, inpPath) {
  const { epanet, ws } = toolkit;
  const { Project, NodeProperty, LinkProperty, CountType, InitHydOption } = epanet;
  const project = new Project(ws);
  ws.writeFile("net.inp", fs.readFileSync(inpPath));
  project.open("net.inp", "net.rpt", "");
  const units = project.getFlowUnits();
  const si = units >= 5;
  const toM = (x) => (si ? x : x * M_PER_FT);
  const toM3s = (q) => (q / PER_CFS[units]) * M3_PER_FT3;
  project.openH();
  project.initH(InitHydOption.InitFlow);
  const t = project.runH();
  if (t !== 0) throw new Error(`runH solved time ${t}, not 0`);

  const nodes = [];
  const nNodes = project.getCount(CountType.NodeCount);
  for (let i = 1; i <= nNodes; i++) {
    const elevation = project.getNodeValue(i, NodeProperty.Elevation);
    const head = project.getNodeValue(i, NodeProperty.Head);
    nodes.push({
      id: project.getNodeId(i),
      type: NODE_TYPES[project.getNodeType(i)],
      elevation_m: toM(elevation),
      head_m: toM(head),
      pressure_head_m: toM(head) - toM(elevation),
      pressure: project.getNodeValue(i, NodeProperty.Pressure),
      demand_m3s: toM3s(project.getNodeValue(i, NodeProperty.Demand)),
    });
  }
  const links = [];
  const nLinks = project.getCount(CountType.LinkCount);
  for (let i = 1; i <= nLinks; i++) {
    const { node1, node2 } = project.getLinkNodes(i);
    links.push({
      id: project.getLinkId(i),
      type: LINK_TYPES[project.getLinkType(i)],
      node1: project.getNodeId(node1),
      node2: project.getNodeId(node2),
      flow_m3s: toM3s(project.getLinkValue(i, LinkProperty.Flow)),
      status: project.getLinkValue(i, LinkProperty.Status) === 0 ? "CLOSED" : "OPEN",
    });
  }
  project.closeH();
  project.close();
  return {
    generator: "tests/data/networks/water/reference/hydraulics.mjs",
    input: path.basename(inpPath),
    epanet_js_version: toolkit.version,
    epanet_version: ws.version,
    flow_units: FLOW_UNITS[units],
    pressure_units: si ? "METERS or KPA (the file's PRESSURE option)" : "PSI",
    time_s: t,
    nodes,
    links,
  };
}

// The first difference between two JSON values, or null.
function difference(a, b, where) {
  if (typeof a === "number" && typeof b === "number") {
    const scale = Math.max(Math.abs(a), Math.abs(b));
    return Math.abs(a - b) <= 1e-9 * scale ? null : `${where}: ${a} != ${b}`;
  }
  if (Array.isArray(a) || Array.isArray(b)) {
    if (!Array.isArray(a) || !Array.isArray(b) || a.length !== b.length)
      return `${where}: arrays differ in length`;
    for (let i = 0; i < a.length; i++) {
      const d = difference(a[i], b[i], `${where}/${i}`);
      if (d) return d;
    }
    return null;
  }
  if (a && b && typeof a === "object" && typeof b === "object") {
    const ka = Object.keys(a).sort(), kb = Object.keys(b).sort();
    if (ka.join() !== kb.join()) return `${where}: members ${ka} != ${kb}`;
    for (const k of ka) {
      const d = difference(a[k], b[k], `${where}/${k}`);
      if (d) return d;
    }
    return null;
  }
  return a === b ? null : `${where}: ${JSON.stringify(a)} != ${JSON.stringify(b)}`;
}

const args = process.argv.slice(2);
let modulesDir = process.cwd();
let check = false;
const files = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === "--modules" && i + 1 < args.length) modulesDir = args[++i];
  else if (args[i] === "--check") check = true;
  else files.push(args[i]);
}
if (files.length !== (check ? 2 : 1)) usage();

const result = solve(await loadToolkit(modulesDir), files[0]);
if (!check) {
  process.stdout.write(JSON.stringify(result, null, 1) + "\n");
} else {
  const fixture = JSON.parse(fs.readFileSync(files[1], "utf8"));
  const d = difference(fixture, result, "");
  if (d) {
    console.error(`${files[1]} no longer matches EPANET: ${d}`);
    process.exit(1);
  }
  console.log(`${path.basename(files[1])}: ${result.nodes.length} nodes and ` +
              `${result.links.length} links match EPANET ${result.epanet_version} to 1e-9`);
}
