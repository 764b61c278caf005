# node of viewpoint
