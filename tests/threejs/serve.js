#!/usr/bin/env node
// A tiny static file server for the three.js check: serves this folder (the
// page and node_modules/three) at / and DATA_DIR at /data/, on 127.0.0.1 only.
// A POST to /result (the page's result JSON) is written to DATA_DIR/result.json
// (whole or not at all: written beside it, then renamed), so the test waits for
// the page in real time instead of on chromium's virtual-time budget.
// usage: node serve.js PORT DATA_DIR   (PORT 0: a free port; prints "listening PORT"
// with the port it listens on when ready)
'use strict';
const http = require('http');
const fs = require('fs');
const path = require('path');

const port = Number(process.argv[2]);
const dataDir = path.resolve(process.argv[3] || '.');
const here = __dirname;
const types = {'.html': 'text/html', '.js': 'text/javascript', '.glb': 'model/gltf-binary',
               '.gltf': 'model/gltf+json', '.json': 'application/json', '.png': 'image/png'};

const server = http.createServer((req, res) => {
  const url = decodeURIComponent(req.url.split('?')[0]);
  if (req.method === 'POST' && url === '/result') {
    const chunks = [];
    req.on('data', (c) => chunks.push(c));
    req.on('end', () => {
      const tmp = path.join(dataDir, 'result.json.tmp');
      fs.writeFileSync(tmp, Buffer.concat(chunks));
      fs.renameSync(tmp, path.join(dataDir, 'result.json'));
      res.writeHead(204);
      res.end();
    });
    return;
  }
  const [root, rel] = url.startsWith('/data/') ? [dataDir, url.slice(6)] : [here, url.slice(1)];
  const file = path.resolve(root, rel || 'silhouette.html');
  if (!file.startsWith(root + path.sep)) {
    res.writeHead(403);
    return res.end();
  }
  fs.readFile(file, (err, data) => {
    if (err) {
      res.writeHead(404);
      return res.end();
    }
    res.writeHead(200, {'Content-Type': types[path.extname(file)] || 'application/octet-stream'});
    res.end(data);
  });
});
server.listen(port, '127.0.0.1', () => console.log(`listening ${server.address().port}`));
