# The store every replica shares: uploads, their baked files, the --models
# bake cache. ReadWriteMany: NFS, CephFS, EFS, Azure Files, Filestore... A
# model is stored by one rename of its whole folder, so any POSIX file system
# with atomic rename in one directory serves (NFS included).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: glserve-store
  labels: {app.kubernetes.io/name: glserve}
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests: {storage: 20Gi}           # above --max-store-bytes (8 GiB) and the bake cache
  # storageClassName: nfs-client        # the cluster's ReadWriteMany class
