// Validates Kubernetes manifests (multi-document YAML, e.g. `kubectl kustomize` output)
// against the Kubernetes API's schemas (kubernetes-models, generated from the OpenAPI
// spec) and the Prometheus Operator's CRD schemas for ServiceMonitor. Unknown kinds fail:
// a manifest this cannot check is not counted as valid.
//
//   kubectl kustomize deploy/k8s/overlays/cpu | node web/tools/validate-k8s.mjs -
//   node web/tools/validate-k8s.mjs FILE.yaml ...
// Prints one line per document; exit status 0 when all are valid.
import { readFile } from 'node:fs/promises';
import { parseAllDocuments } from 'yaml';

// apiVersion (group/version) -> the package that models it.
function modulePath(apiVersion, kind) {
  if (apiVersion === 'monitoring.coreos.com/v1') {
    return `@kubernetes-models/prometheus-operator/monitoring.coreos.com/v1/${kind}`;
  }
  return `kubernetes-models/${apiVersion}/${kind}`;  // "v1" is the core group
}

async function readInput(name) {
  if (name !== '-') return readFile(name, 'utf8');
  const chunks = [];
  for await (const c of process.stdin) chunks.push(c);
  return Buffer.concat(chunks).toString('utf8');
}

const inputs = process.argv.slice(2);
if (inputs.length === 0) {
  console.error('usage: node validate-k8s.mjs FILE.yaml|- ...');
  process.exit(2);
}
let failures = 0, count = 0;
for (const input of inputs) {
  for (const doc of parseAllDocuments(await readInput(input))) {
    if (doc.errors.length) {
      console.log(`${input}: YAML error: ${doc.errors[0].message}`);
      ++failures;
      continue;
    }
    const object = doc.toJS();
    if (object === null) continue;
    ++count;
    const where = `${input}: ${object.kind ?? '?'} ${object.metadata?.name ?? '?'}`;
    let Model;
    try {
      const module = await import(modulePath(object.apiVersion, object.kind));
      Model = module[object.kind];
    } catch {
      Model = undefined;
    }
    if (!Model) {
      console.log(`${where}: no schema for ${object.apiVersion} ${object.kind}`);
      ++failures;
      continue;
    }
    try {
      new Model(object).validate();
      console.log(`${where}: valid ${object.apiVersion}`);
    } catch (e) {
      console.log(`${where}: INVALID: ${e.message}`);
      ++failures;
    }
  }
}
console.log(`${count} documents, ${failures} failing`);
process.exit(failures === 0 && count > 0 ? 0 : 1);
