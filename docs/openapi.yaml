openapi: 3.1.0
info:
  title: glserve
  version: "1"
  summary: Phong-shaded, textured frames of the paper's house and of glTF, OBJ, 3D Studio, STL and PLY models, rendered on the server.
  description: |
    One frame per request: every field is optional, the answer's `X-View` is
    the resulting view, ready to send back as `view`, so the server keeps no
    session. docs/api.md in the repository says the same in prose; the server
    serves this document at `GET /openapi.json`.
servers:
  - url: http://127.0.0.1:8080
    description: "`./run` on this machine"
security:
  - {}
  - bearer: []
tags:
  - name: frames
    description: rendering
  - name: service
    description: the catalog, health, metrics, the page
paths:
  /render:
    get:
      tags: [frames]
      operationId: renderByQuery
      summary: A frame, its fields as query parameters
      description: |
        The fields of the JSON body as query parameters: nested names joined
        with dots (`view.yaw=30`), vectors comma-separated
        (`light.position=1,2,3`). A GET's URL is its whole request, so its
        answer may be cached (`--cache-max-age`).
      parameters:
        - $ref: "#/components/parameters/IfNoneMatch"
        - {name: width, in: query, schema: {type: integer, minimum: 1, maximum: 4096}}
        - {name: height, in: query, schema: {type: integer, minimum: 1, maximum: 4096}}
        - {name: model, in: query, schema: {type: string}}
        - {name: view.orientation, in: query, style: form, explode: false, schema: {$ref: "#/components/schemas/Quaternion"}}
        - {name: view.yaw, in: query, schema: {type: number}}
        - {name: view.pitch, in: query, schema: {type: number}}
        - {name: view.roll, in: query, schema: {type: number}}
        - {name: view.distance, in: query, schema: {type: number}}
        - {name: view.fov, in: query, schema: {type: number, minimum: 1, maximum: 170}}
        - {name: view.offset, in: query, style: form, explode: false, schema: {$ref: "#/components/schemas/Vector2"}}
        - {name: rotate.dx, in: query, schema: {type: number}}
        - {name: rotate.dy, in: query, schema: {type: number}}
        - {name: pan.dx, in: query, schema: {type: number}}
        - {name: pan.dy, in: query, schema: {type: number}}
        - {name: zoom, in: query, schema: {type: number}}
        - {name: light.position, in: query, style: form, explode: false, schema: {$ref: "#/components/schemas/Vector3"}}
        - {name: light.ambient, in: query, style: form, explode: false, schema: {$ref: "#/components/schemas/Color"}}
        - {name: light.diffuse, in: query, style: form, explode: false, schema: {$ref: "#/components/schemas/Color"}}
        - {name: light.specular, in: query, style: form, explode: false, schema: {$ref: "#/components/schemas/Color"}}
        - {name: material.ambient, in: query, style: form, explode: false, schema: {$ref: "#/components/schemas/Color"}}
        - {name: material.diffuse, in: query, style: form, explode: false, schema: {$ref: "#/components/schemas/Color"}}
        - {name: material.specular, in: query, style: form, explode: false, schema: {$ref: "#/components/schemas/Color"}}
        - {name: material.shininess, in: query, schema: {type: number, minimum: 0, maximum: 10000}}
        - {name: texture, in: query, schema: {$ref: "#/components/schemas/Texture"}}
        - {name: shading, in: query, schema: {$ref: "#/components/schemas/Shading"}}
        - {name: sampling, in: query, schema: {$ref: "#/components/schemas/Sampling"}}
        - {name: msaa, in: query, schema: {$ref: "#/components/schemas/Msaa"}}
        - {name: aa, in: query, schema: {$ref: "#/components/schemas/Antialiasing"}}
        - {name: background, in: query, style: form, explode: false, schema: {$ref: "#/components/schemas/UnitColor"}}
        - {name: lod.max_pixel_error, in: query, schema: {type: number, minimum: 0, maximum: 1000000}}
        - {name: lod.level, in: query, schema: {type: integer, minimum: 0, maximum: 64}}
        - {name: png.level, in: query, schema: {type: integer, minimum: 0, maximum: 9}}
        - {name: png.filter, in: query, schema: {$ref: "#/components/schemas/PngFilter"}}
        - {name: format, in: query, schema: {$ref: "#/components/schemas/Format"}}
        - {name: quality, in: query, schema: {type: integer, minimum: 1, maximum: 100}}
        - {name: subsampling, in: query, schema: {type: integer, enum: [420, 444]}}
      responses:
        "200": {$ref: "#/components/responses/Frame"}
        "304": {$ref: "#/components/responses/NotModified"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "414": {$ref: "#/components/responses/EdgeRefusal"}
        "431": {$ref: "#/components/responses/EdgeRefusal"}
        "500": {$ref: "#/components/responses/InternalError"}
        "503": {$ref: "#/components/responses/Unavailable"}
    post:
      tags: [frames]
      operationId: renderByBody
      summary: A frame, its fields as a JSON body
      description: |
        The body is read as JSON whatever its `Content-Type` says (curl -d sends
        a form type). The query may hold `model` alone (the body's, if it has
        one, must agree), so that a load balancer routes by the model without
        reading the body. Its answer says `no-cache`: HTTP caches key on the
        URL, and a POST's request is its body.
      parameters:
        - $ref: "#/components/parameters/IfNoneMatch"
        - {name: model, in: query, schema: {type: string, minLength: 1, maxLength: 512}, description: "The body's model, for a balancer's hash (nginx: `hash $arg_model consistent`)."}
      requestBody:
        required: false
        content:
          application/json:
            schema: {$ref: "#/components/schemas/RenderRequest"}
            example: {width: 512, height: 512, view: {yaw: 30, pitch: 15}, texture: wood}
      responses:
        "200": {$ref: "#/components/responses/Frame"}
        "304": {$ref: "#/components/responses/NotModified"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "408": {$ref: "#/components/responses/EdgeRefusal"}
        "413": {$ref: "#/components/responses/EdgeRefusal"}
        "500": {$ref: "#/components/responses/InternalError"}
        "503": {$ref: "#/components/responses/Unavailable"}
  /models:
    get:
      tags: [service]
      operationId: listModels
      summary: The catalog
      description: The house, each model of `--models` and each uploaded model (with its `id`), and each refused file with its reason, named relative to the `--models` argument it came from.
      responses:
        "200":
          description: The catalog.
          headers: {X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Catalog"}
        "401": {$ref: "#/components/responses/Unauthorized"}
    post:
      tags: [service]
      operationId: uploadModel
      summary: Upload a model
      description: |
        One model file typed by its Content-Type (or `application/octet-stream`
        with `?filename=`), or `multipart/form-data` with the model and the files
        it names (a `.gltf` with its `.bin` and images, an `.obj` with its `.mtl`
        and images). A name inside the model resolves only to a part of the same
        upload. The body streams to the store; the model is baked in a child
        process under limits and stored whole. Its id is the SHA-256 of the
        upload's canonical form: for each part in byte order of their names, the
        name's length as 8 bytes little-endian, the name, the part's length as 8
        bytes little-endian, its bytes. A single file is one part named by
        `filename`, or `model.EXT` by its type. The same upload twice is one model.
      parameters:
        - {name: filename, in: query, schema: {type: string}, description: "The file's name (its extension says its format); required with application/octet-stream."}
        - {name: name, in: query, schema: {type: string, maxLength: 256}, description: "A label for listings; not the key."}
      requestBody:
        required: true
        content:
          model/gltf-binary: {schema: {type: string, contentMediaType: model/gltf-binary}}
          model/gltf+json: {schema: {type: string, contentMediaType: model/gltf+json}}
          model/obj: {schema: {type: string, contentMediaType: model/obj}}
          model/stl: {schema: {type: string, contentMediaType: model/stl}}
          model/x-ply: {schema: {type: string, contentMediaType: model/x-ply}}
          application/x-3ds: {schema: {type: string, contentMediaType: application/x-3ds}}
          application/octet-stream: {schema: {type: string, contentMediaType: application/octet-stream}}
          multipart/form-data:
            schema:
              type: object
              properties:
                file:
                  description: Each part with a filename is a file of the upload (the model and what it names), whatever its field's name.
                  oneOf:
                    - {type: string, contentMediaType: application/octet-stream}
                    - {type: array, items: {type: string, contentMediaType: application/octet-stream}}
                name: {type: string, maxLength: 256}
      responses:
        "201":
          description: Stored now.
          headers:
            X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}
            Location: {schema: {type: string}, description: "`/models/{id}`"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/CatalogModel"}
        "200":
          description: Stored before (the same upload); the same id.
          headers:
            X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}
            Location: {schema: {type: string}}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/CatalogModel"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/UploadsOff"}
        "413": {$ref: "#/components/responses/EdgeRefusal"}
        "415": {$ref: "#/components/responses/Refused"}
        "422": {$ref: "#/components/responses/Refused"}
        "500": {$ref: "#/components/responses/InternalError"}
        "507": {$ref: "#/components/responses/Refused"}
  /models/{id}:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}, description: "An upload's id (64 hex digits), or a catalog name"}
    get:
      tags: [service]
      operationId: getModel
      summary: One model's entry
      responses:
        "200":
          description: The model's entry, as `GET /models` lists it.
          headers: {X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/CatalogModel"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/Refused"}
    delete:
      tags: [service]
      operationId: deleteModel
      summary: Delete an uploaded model
      description: Gone at once for every replica that shares the store. The house and `--models` entries cannot be deleted (405).
      responses:
        "204":
          description: Deleted.
          headers: {X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/Refused"}
        "405": {$ref: "#/components/responses/Refused"}
  /healthz:
    get:
      tags: [service]
      operationId: health
      summary: Whether the GL workers are alive
      security: [{}]
      responses:
        "400": {$ref: "#/components/responses/EdgeRefusal"}
        "200":
          description: At least one worker is alive (`ok`, or `degraded` when some are not).
          headers: {X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Health"}
        "503":
          description: No worker is alive (`down`), or the server is stopping (`draining`, after SIGTERM, on a connection still open).
          headers:
            X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}
            Retry-After: {$ref: "#/components/headers/Retry-After"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Health"}
  /metrics:
    get:
      tags: [service]
      operationId: metrics
      summary: Prometheus text
      responses:
        "200":
          description: Requests by route and status, a histogram per stage, frames, triangles drawn, queue depth, connections the server closed by reason.
          headers: {X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}}
          content:
            text/plain:
              schema: {type: string}
        "401": {$ref: "#/components/responses/Unauthorized"}
  /openapi.json:
    get:
      tags: [service]
      operationId: openapi
      summary: This document, as JSON
      security: [{}]
      responses:
        "400": {$ref: "#/components/responses/EdgeRefusal"}
        "200":
          description: The contract.
          headers: {X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}}
          content:
            application/json:
              schema: {type: object}
  /:
    get:
      tags: [service]
      operationId: page
      summary: The viewer page
      security: [{}]
      responses:
        "400": {$ref: "#/components/responses/EdgeRefusal"}
        "200":
          description: index.html
          headers: {X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}}
          content:
            text/html:
              schema: {type: string}
  /app.js:
    get:
      tags: [service]
      operationId: pageScript
      summary: The page's script
      security: [{}]
      responses:
        "400": {$ref: "#/components/responses/EdgeRefusal"}
        "200":
          description: app.js
          headers: {X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}}
          content:
            text/javascript:
              schema: {type: string}
  /style.css:
    get:
      tags: [service]
      operationId: pageStyle
      summary: The page's stylesheet
      security: [{}]
      responses:
        "400": {$ref: "#/components/responses/EdgeRefusal"}
        "200":
          description: style.css
          headers: {X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}}
          content:
            text/css:
              schema: {type: string}
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: "With `--auth-token T` (or `GLSERVE_TOKEN`), `/render`, `/models` and `/metrics` need `Authorization: Bearer T`."
  parameters:
    IfNoneMatch:
      name: If-None-Match
      in: header
      description: A frame's `ETag`; a match is answered 304 without rendering.
      schema: {type: string}
  headers:
    X-Request-Id:
      description: Unique per request, across restarts and replicas; a 500's body and the log name it too.
      schema: {type: string}
    Retry-After:
      description: Seconds to wait before trying again.
      schema: {type: string}
    ETag:
      description: A strong tag of everything that decides the frame's bytes (the request, the view, the model, the GL driver, the build's render version).
      schema: {type: string}
    Cache-Control:
      description: "`public, max-age=N` for a GET frame (`private` with a token), `no-cache` for a POST."
      schema: {type: string}
    X-View:
      description: The resulting view as JSON, ready to send back as `view`.
      schema: {type: string}
    Server-Timing:
      description: "`queue`, `render`, `resolve`, `readback` and `encode`, in ms."
      schema: {type: string}
    X-LOD:
      description: "What was drawn: `levels=L:N,...; triangles=T; full=F; culled=C; error=E`, then `clusters=K` (clusters culled), `mapped=M` and, with gpaa, `edges=K` or `edges=too many, not drawn`."
      schema: {type: string}
    X-Antialiasing:
      description: The method the frame was drawn with (`auto` resolved), MSAA by the samples GL allocated.
      schema: {type: string}
  responses:
    Frame:
      description: The frame.
      headers:
        X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}
        ETag: {$ref: "#/components/headers/ETag"}
        Cache-Control: {$ref: "#/components/headers/Cache-Control"}
        X-View: {$ref: "#/components/headers/X-View"}
        Server-Timing: {$ref: "#/components/headers/Server-Timing"}
        X-LOD: {$ref: "#/components/headers/X-LOD"}
        X-Antialiasing: {$ref: "#/components/headers/X-Antialiasing"}
      content:
        image/png:
          schema: {type: string, contentMediaType: image/png}
        image/jpeg:
          schema: {type: string, contentMediaType: image/jpeg}
    NotModified:
      description: The client's `If-None-Match` holds this frame's ETag; nothing was rendered.
      headers:
        X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}
        ETag: {$ref: "#/components/headers/ETag"}
        Cache-Control: {$ref: "#/components/headers/Cache-Control"}
        X-View: {$ref: "#/components/headers/X-View"}
    BadRequest:
      description: A field is wrong; `field` names it.
      headers: {X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}}
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    Unauthorized:
      description: No or a wrong bearer token.
      headers:
        X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}
        WWW-Authenticate:
          schema: {type: string}
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    Refused:
      description: The request is refused; `error` says why.
      headers: {X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}}
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    UploadsOff:
      description: The server runs with `--store none`.
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    EdgeRefusal:
      description: Refused while the request was read, on any route (framing, size, pace; 400, 408, 413, 414, 431, 501, 505); the connection is closed after it.
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    InternalError:
      description: Something failed inside the server; the log says what under the request id.
      headers: {X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}}
      content:
        application/json:
          schema: {$ref: "#/components/schemas/InternalError"}
    Unavailable:
      description: The render queue is full, the request waited past its deadline, too many expensive encodes at once, or no GL worker is left.
      headers:
        X-Request-Id: {$ref: "#/components/headers/X-Request-Id"}
        Retry-After: {$ref: "#/components/headers/Retry-After"}
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
  schemas:
    Vector2:
      type: array
      items: {type: number}
      minItems: 2
      maxItems: 2
    Vector3:
      type: array
      items: {type: number}
      minItems: 3
      maxItems: 3
    Quaternion:
      description: A unit quaternion (w, x, y, z); normalized by the server, zero refused.
      type: array
      items: {type: number}
      minItems: 4
      maxItems: 4
    Color:
      type: array
      items: {type: number, minimum: 0, maximum: 100}
      minItems: 3
      maxItems: 3
    UnitColor:
      type: array
      items: {type: number, minimum: 0, maximum: 1}
      minItems: 3
      maxItems: 3
    Drag:
      description: A drag in pixels.
      type: object
      additionalProperties: false
      properties:
        dx: {type: number}
        dy: {type: number}
    View:
      description: An absolute view; `orientation` or `yaw`/`pitch`/`roll` (degrees), not both.
      type: object
      additionalProperties: false
      properties:
        orientation: {$ref: "#/components/schemas/Quaternion"}
        yaw: {type: number}
        pitch: {type: number}
        roll: {type: number}
        distance: {type: number}
        fov: {type: number, minimum: 1, maximum: 170}
        offset: {$ref: "#/components/schemas/Vector2"}
    Light:
      type: object
      additionalProperties: false
      properties:
        position: {$ref: "#/components/schemas/Vector3"}
        ambient: {$ref: "#/components/schemas/Color"}
        diffuse: {$ref: "#/components/schemas/Color"}
        specular: {$ref: "#/components/schemas/Color"}
    Material:
      type: object
      additionalProperties: false
      properties:
        ambient: {$ref: "#/components/schemas/Color"}
        diffuse: {$ref: "#/components/schemas/Color"}
        specular: {$ref: "#/components/schemas/Color"}
        shininess: {type: number, minimum: 0, maximum: 10000}
    Lod:
      description: "`max_pixel_error` or `level`, not both."
      type: object
      additionalProperties: false
      properties:
        max_pixel_error: {type: number, minimum: 0, maximum: 1000000}
        level: {type: integer, minimum: 0, maximum: 64}
    Png:
      type: object
      additionalProperties: false
      properties:
        level: {type: integer, minimum: 0, maximum: 9}
        filter: {$ref: "#/components/schemas/PngFilter"}
    Texture: {type: string, enum: [model, brick, wood, none]}
    Shading: {type: string, enum: [phong, gouraud]}
    Sampling: {type: string, enum: [nearest, bilinear, trilinear]}
    Msaa: {type: integer, enum: [0, 1, 2, 4]}
    Antialiasing: {type: string, enum: [auto, none, msaa2, msaa4, msaa2-shader, msaa4-shader, fxaa, ssaa2, gpaa]}
    PngFilter: {type: string, enum: [none, sub, up, avg, paeth, all]}
    Format: {type: string, enum: [png, jpeg]}
    RenderRequest:
      type: object
      additionalProperties: false
      properties:
        width: {type: integer, minimum: 1, maximum: 4096, default: 512}
        height: {type: integer, minimum: 1, maximum: 4096, default: 512}
        model: {type: string, default: house, description: "A name of `GET /models`."}
        view: {$ref: "#/components/schemas/View"}
        rotate: {$ref: "#/components/schemas/Drag"}
        pan: {$ref: "#/components/schemas/Drag"}
        zoom: {type: number, default: 0}
        light: {$ref: "#/components/schemas/Light"}
        material: {$ref: "#/components/schemas/Material"}
        texture: {$ref: "#/components/schemas/Texture"}
        shading: {$ref: "#/components/schemas/Shading"}
        sampling: {$ref: "#/components/schemas/Sampling"}
        msaa: {$ref: "#/components/schemas/Msaa"}
        aa: {$ref: "#/components/schemas/Antialiasing"}
        background: {$ref: "#/components/schemas/UnitColor"}
        lod: {$ref: "#/components/schemas/Lod"}
        png: {$ref: "#/components/schemas/Png"}
        format: {$ref: "#/components/schemas/Format"}
        quality: {type: integer, minimum: 1, maximum: 100}
        subsampling: {type: string, enum: ["420", "444"]}
    Error:
      type: object
      additionalProperties: false
      required: [error]
      properties:
        error: {type: string, description: One line saying what is wrong and what to do.}
        field: {type: string, description: "The field at fault, as a path: `light.position[1]`."}
    InternalError:
      type: object
      additionalProperties: false
      required: [error, request_id]
      properties:
        error: {type: string}
        request_id: {type: string}
    Bounds:
      type: object
      additionalProperties: false
      required: [min, max]
      properties:
        min: {$ref: "#/components/schemas/Vector3"}
        max: {$ref: "#/components/schemas/Vector3"}
    CatalogModel:
      type: object
      additionalProperties: false
      required: [name, triangles, primitives, materials, textures, bounds, gpu_bytes]
      properties:
        name: {type: string}
        default: {type: boolean}
        triangles: {type: integer}
        primitives: {type: integer}
        materials: {type: integer}
        textures: {type: integer}
        bounds: {$ref: "#/components/schemas/Bounds"}
        gpu_bytes: {type: integer}
        id: {type: string, description: "An upload's id: the SHA-256 of its canonical form; `model` in a render request takes it."}
        stored_bytes: {type: integer, description: "An upload's bytes in the store: its parts, baked file and metadata."}
    Catalog:
      type: object
      additionalProperties: false
      required: [models, refused]
      properties:
        models:
          type: array
          items: {$ref: "#/components/schemas/CatalogModel"}
        refused:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [path, reason]
            properties:
              path: {type: string}
              reason: {type: string}
    Health:
      type: object
      additionalProperties: false
      required: [status, workers, workers_alive]
      properties:
        status: {type: string, enum: [ok, degraded, down, draining]}
        workers: {type: integer}
        workers_alive: {type: integer}
        gl_renderer: {type: string}
        gl_version: {type: string}
        render_version: {type: string}
        gl_displays: {type: integer}
        queue_depth: {type: integer}
        queue_capacity: {type: integer}
        heavy_encodes: {type: integer}
        heavy_encode_slots: {type: integer}
