<robot name='urdf'/>
