# owned by the server work
