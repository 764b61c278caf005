# core of viewpoint (see components/viewpoint/README.md)
