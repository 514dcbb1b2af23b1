// The deployment as shipped: every manifest of deploy/kubernetes/ validates against the Kubernetes
// schemas (kubernetes-models), and a manifest broken on purpose does not; the Containerfile installs
// its runtime packages from scripts/packages.txt, the one list setup.sh reads too; every library
// the built glserve links comes from one of those runtime packages.
// Usage: node deploy.test.mjs GLSERVE_BINARY
import { execFileSync } from "node:child_process";
import { readdirSync, readFileSync } from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { parseAllDocuments } from "yaml";

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "../..");
const [binary] = process.argv.slice(2);
const results = [];
async function check(name, fn) {
  try {
    await fn();
    results.push(true);
    console.log(`ok   ${name}`);
  } catch (e) {
    results.push(false);
    console.log(`FAIL ${name}: ${e.message}`);
  }
}
function assert(condition, message) {
  if (!condition) throw new Error(message);
}

// The kubernetes-models class of a manifest: kubernetes-models/<group>/<version> exports <Kind>.
async function modelOf(manifest) {
  const [group, version] = manifest.apiVersion.includes("/") ? manifest.apiVersion.split("/") : [null, manifest.apiVersion];
  const module = await import(`kubernetes-models/${group ? `${group}/` : ""}${version}`);
  const Model = module[manifest.kind];
  assert(Model, `kubernetes-models has no ${manifest.kind} in ${manifest.apiVersion}`);
  return Model;
}
async function validate(manifest) {
  const Model = await modelOf(manifest);
  new Model(manifest).validate();  // throws with the schema's complaint
}

const folder = path.join(root, "deploy/kubernetes");
const manifests = [];
for (const file of readdirSync(folder).filter((f) => f.endsWith(".yaml")).sort())
  for (const doc of parseAllDocuments(readFileSync(path.join(folder, file), "utf8"))) {
    if (doc.errors.length) throw new Error(`${file}: ${doc.errors[0].message}`);
    manifests.push({ file, object: doc.toJS() });
  }

await check("every manifest validates against the Kubernetes schemas", async () => {
  const kinds = new Set(manifests.map((m) => m.object.kind));
  for (const kind of ["Deployment", "Service", "PersistentVolumeClaim", "HorizontalPodAutoscaler", "PodDisruptionBudget", "Ingress"])
    assert(kinds.has(kind), `no ${kind} among ${[...kinds].join(", ")}`);
  for (const { file, object } of manifests) {
    try {
      await validate(object);
    } catch (e) {
      throw new Error(`${file} (${object.kind}): ${e.message}`);
    }
  }
});

await check("a manifest broken on purpose is refused (the check can fail)", async () => {
  const deployment = structuredClone(manifests.find((m) => m.object.kind === "Deployment").object);
  deployment.spec.replicas = "three";
  deployment.spec.template.spec.containers[0].ports[0].containerPort = -1;
  let refused = false;
  try {
    await validate(deployment);
  } catch {
    refused = true;
  }
  assert(refused, "replicas \"three\" and port -1 passed the schema");
});

await check("the Deployment's CPUs match its --workers, and the store is the ReadWriteMany claim", async () => {
  const d = manifests.find((m) => m.object.kind === "Deployment").object;
  const c = d.spec.template.spec.containers[0];
  const workers = Number(c.args[c.args.indexOf("--workers") + 1]);
  assert(Number(c.resources.requests.cpu) === workers && Number(c.resources.limits.cpu) === workers,
    `--workers ${workers}, CPU request ${c.resources.requests.cpu}, limit ${c.resources.limits.cpu}`);
  assert(c.readinessProbe.httpGet.path === "/healthz" && c.livenessProbe.httpGet.path === "/healthz", "probes not on /healthz");
  assert(c.lifecycle.preStop, "no preStop");
  assert(c.env.some((e) => e.name === "GLSERVE_TOKEN" && e.valueFrom.secretKeyRef), "the token is not from a Secret");
  const claim = d.spec.template.spec.volumes.find((v) => v.persistentVolumeClaim).persistentVolumeClaim.claimName;
  const pvc = manifests.find((m) => m.object.kind === "PersistentVolumeClaim" && m.object.metadata.name === claim);
  assert(pvc && pvc.object.spec.accessModes.includes("ReadWriteMany"), `claim ${claim} is not ReadWriteMany`);
  const store = c.args[c.args.indexOf("--store") + 1];
  assert(c.volumeMounts.some((v) => v.mountPath === store), `--store ${store} is not the claim's mount`);
});

const packages = readFileSync(path.join(root, "scripts/packages.txt"), "utf8").split("\n")
  .filter((l) => l.trim() && !l.startsWith("#")).map((l) => l.trim().split(/\s+/));
const runtime = new Set(packages.filter(([, role]) => role === "runtime").map(([name]) => name));

await check("the Containerfile and setup.sh install from one list, scripts/packages.txt", async () => {
  const containerfile = readFileSync(path.join(root, "deploy/Containerfile"), "utf8").replace(/\\\n/g, " ");
  const installs = containerfile.split("\n").filter((l) => /apt-get install/.test(l));
  assert(installs.length === 1, `${installs.length} apt-get install lines in the Containerfile`);
  assert(/\$\(awk '[^']*\$2 == "runtime"[^']*' \/tmp\/packages.txt\)/.test(installs[0]) &&
         !/install[^$]*\b(lib[a-z0-9.+-]+)\b[^$]*\$\(/.test(installs[0]),
    `the runtime stage names packages of its own: ${installs[0].trim()}`);
  assert(/COPY scripts\/packages.txt/.test(containerfile), "the Containerfile does not copy scripts/packages.txt");
  assert(/RUN scripts\/setup.sh/.test(containerfile), "the build stage does not build with scripts/setup.sh");
  const setup = readFileSync(path.join(root, "scripts/setup.sh"), "utf8");
  assert(/scripts\/packages.txt/.test(setup) && !/apt-get install[^\n]*lib[a-z]/.test(setup), "setup.sh has a list of its own");
});

await check("every library glserve links comes from a runtime package of the list", async () => {
  const needed = execFileSync("readelf", ["-d", binary], { encoding: "utf8" }).split("\n")
    .map((l) => l.match(/\(NEEDED\)\s+Shared library: \[(.+)\]/)).filter(Boolean).map((m) => m[1]);
  assert(needed.length > 5, `readelf found ${needed.length} libraries`);
  const resolved = execFileSync("ldd", [binary], { encoding: "utf8" });
  const base = new Set(["libc6", "libstdc++6", "libgcc-s1"]);  // in debian:12-slim already
  const missing = [];
  for (const lib of needed) {
    const m = resolved.match(new RegExp(`^\\s*${lib.replace(/[.+]/g, "\\$&")} => (\\S+)`, "m"));
    assert(m, `ldd does not resolve ${lib}`);
    let owner = "";
    for (const candidate of [execFileSync("readlink", ["-f", m[1]], { encoding: "utf8" }).trim(), m[1]]) {
      try {
        owner = execFileSync("dpkg", ["-S", candidate], { encoding: "utf8", stdio: ["ignore", "pipe", "ignore"] }).split(":")[0];
        break;
      } catch { /* try the next name */ }
    }
    assert(owner, `no Debian package holds ${m[1]}`);
    if (!runtime.has(owner) && !base.has(owner)) missing.push(`${lib} (${owner})`);
  }
  assert(missing.length === 0, `not in the runtime list: ${missing.join(", ")}`);
});

const failed = results.filter((ok) => !ok).length;
console.log(`${results.length - failed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
